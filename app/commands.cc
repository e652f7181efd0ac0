#include <cstdlib>

#include "app/command.h"
#include "app/command_list.h"

namespace heed::app {

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      {"simulate", "render a scenario into two camera streams and truth.json", RunSimulate},
      {"track", "track the blocks' 3-D positions from two camera streams (JSON)", RunTrack},
      {"recognize", "recognise the demonstrated task from two camera streams (JSON)", RunRecognize},
      {"run", "the main job: recognise the default simulated demonstration, headless", RunRun},
      {"eval", "run scenarios from pixels and score them against their expected task (Table I)", RunEval},
      {"consensus", "combine several recognitions of one task into one script, each step's agreement",
       RunConsensus},
      {"export", "write the approved task script (heed-task/1) of a recognised demonstration", RunExport},
      {"simon-sim", "Simon's stand-in: a rosbridge server that carries out task scripts", RunSimonSim},
      {"send", "send a task script to the robot over rosbridge, step by step", RunSend},
      {"bench", "time every pipeline stage against the plain approach on the same frames", RunBench},
      {"devset", "write the development set of scenarios (both tasks, five personas)", RunDevset},
      {"gui", "the teaching station: camera views, TRV bars, confidence plot, task review", RunGui},
      {"render", "render the teaching-station window at a frame to a PNG, headless", RunRender},
      {"record", "record a demonstration into a session folder (frames + every stage, SQLite)", RunRecord},
      {"replay", "run the pipeline again over a session's frames and report any difference", RunReplay},
      {"export-csv", "a session's per-frame traces as CSV for PlotJuggler", RunExportCsv},
  };
  return commands;
}

std::string ResourceDir() {
  if (const char* env = std::getenv("HEED_RESOURCE_DIR")) return env;
  return HEED_RESOURCE_DIR;
}

std::string DefaultScenarioPath() { return ResourceDir() + "/scenarios/task1-example.json"; }

}  // namespace heed::app
