#pragma once

#include <string>
#include <vector>

// Entry points of the subcommands, one file each.
namespace heed::app {

int RunSimulate(const std::vector<std::string>& args);
int RunTrack(const std::vector<std::string>& args);
int RunDevset(const std::vector<std::string>& args);
int RunRecognize(const std::vector<std::string>& args);
int RunRun(const std::vector<std::string>& args);
int RunEval(const std::vector<std::string>& args);
int RunGui(const std::vector<std::string>& args);
int RunRender(const std::vector<std::string>& args);
int RunExport(const std::vector<std::string>& args);
int RunConsensus(const std::vector<std::string>& args);
int RunSimonSim(const std::vector<std::string>& args);
int RunSend(const std::vector<std::string>& args);
int RunRecord(const std::vector<std::string>& args);
int RunReplay(const std::vector<std::string>& args);
int RunExportCsv(const std::vector<std::string>& args);
int RunBench(const std::vector<std::string>& args);

}  // namespace heed::app
