// `heed simon-sim`: Simon's stand-in, a rosbridge v2 server on loopback that
// carries out task scripts on its own model of the desk.

#include <cstdio>
#include <string>
#include <vector>

#include <QCoreApplication>

#include "app/command_list.h"
#include "app/option_values.h"
#include "engine/robot/rosbridge.h"
#include "engine/robot/simon_server.h"
#include "engine/sim/scenario.h"

namespace heed::app {
namespace {

void PrintSimonSimHelp() {
  std::printf(
      "usage: heed simon-sim [--port N] [--scenario FILE [--initial|--final]] [--step-time S]\n"
      "                      [--bridge-threads shared|new] [--lenient]\n"
      "                      [--fault drop-after:K|refuse:K|slow:S|malformed] [--quiet]\n\n"
      "Simon's stand-in: a rosbridge v2 server on 127.0.0.1 serving the action\n"
      "/simon/execute_task (heed_interfaces/action/ExecuteTask) and the service\n"
      "/simon/check_task (heed_interfaces/srv/CheckTask), docs/robot-link.md. It keeps\n"
      "its own model of the desk, carries out each primitive with the forward models'\n"
      "meaning, refuses a step it cannot do with the reason, streams feedback per step,\n"
      "honours cancel and reports the final desk. Every goal starts afresh from the\n"
      "start desk. It answers as rosbridge 2.x in front of a ROS 2 action server\n"
      "does: a second goal is rejected, a bridge failure is result false with the\n"
      "reason as a string, what a bridge only logs gets no reply, and a client that\n"
      "leaves does not cancel its goal. Prints \"simon-sim: listening on\n"
      "ws://127.0.0.1:PORT\" when ready.\n\n"
      "options:\n"
      "  --port N          TCP port (default %d; 0 = any free port)\n"
      "  --scenario FILE   start from this scenario's desk (default: each task's own desk)\n"
      "  --initial         ... its initial layout (the default)\n"
      "  --final           ... the layout at the end of its demonstration\n"
      "  --step-time S     seconds per step (default 0.5)\n"
      "  --bridge-threads shared|new\n"
      "                    shared (rosbridge's default, send_action_goals_in_new_thread:=false):\n"
      "                    a goal occupies its client's one reader until its result, so a\n"
      "                    cancel is read only after the goal has ended; new (:=true): a\n"
      "                    cancel is read at once and stops the goal between steps\n"
      "  --lenient         answer with a status message where a bridge only logs (not JSON,\n"
      "                    unknown op, missing field) and name the goal a busy Simon runs\n"
      "  --fault F         inject a fault: drop-after:K (close the connection after step K),\n"
      "                    refuse:K (refuse step K), slow:S (every reply S seconds late),\n"
      "                    malformed (answer with a message that is not JSON)\n"
      "  --quiet           no event log on stderr\n",
      rosbridge::kDefaultPort);
}

double Seconds(const std::string& option, const std::string& text) {
  size_t used = 0;
  double v = -1;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(v >= 0))
    throw std::invalid_argument(option + " expects seconds >= 0, got '" + text + "'");
  return v;
}

}  // namespace

int RunSimonSim(const std::vector<std::string>& args) {
  SimonServerOptions options;
  options.port = rosbridge::kDefaultPort;
  std::string scenario_path;
  bool final_layout = false, layout_given = false, quiet = false;
  for (ArgumentCursor in(args); in.Next();) {
    const std::string& a = in.arg();
    if (a == "--help" || a == "-h") {
      PrintSimonSimHelp();
      return 0;
    } else if (a == "--port") {
      const std::string v = in.Value();
      if (v.empty() || v.size() > 5 || v.find_first_not_of("0123456789") != std::string::npos ||
          std::stoi(v) > 65535) {
        std::fprintf(stderr, "heed simon-sim: --port expects 0..65535, got '%s'\n", v.c_str());
        return 2;
      }
      options.port = std::stoi(v);
    } else if (a == "--scenario") {
      scenario_path = in.Value();
    } else if (a == "--initial" || a == "--final") {
      final_layout = a == "--final";
      layout_given = true;
    } else if (a == "--step-time") {
      options.step_time_s = Seconds(a, in.Value());
    } else if (a == "--fault") {
      if (Status s = ParseSimonFault(in.Value(), &options.fault); !s.ok()) {
        std::fprintf(stderr, "heed simon-sim: %s\n", s.message().c_str());
        return 2;
      }
    } else if (a == "--bridge-threads") {
      const std::string v = in.Value();
      if (v == "shared") {
        options.bridge_threads = SimonServerOptions::BridgeThreads::kShared;
      } else if (v == "new") {
        options.bridge_threads = SimonServerOptions::BridgeThreads::kNew;
      } else {
        std::fprintf(stderr, "heed simon-sim: --bridge-threads expects shared or new, got '%s'\n", v.c_str());
        return 2;
      }
    } else if (a == "--lenient") {
      options.lenient = true;
    } else if (a == "--quiet") {
      quiet = true;
    } else {
      std::fprintf(stderr, "heed simon-sim: unknown argument '%s' (see --help)\n", a.c_str());
      return 2;
    }
  }
  if (layout_given && scenario_path.empty()) {
    std::fprintf(stderr, "heed simon-sim: --initial/--final need --scenario FILE\n");
    return 2;
  }
  if (!scenario_path.empty()) {
    ScenarioLoadResult loaded = LoadScenarioFile(scenario_path);
    if (!loaded.status.ok()) {
      std::fprintf(stderr, "heed simon-sim: %s\n", loaded.status.message().c_str());
      return 1;
    }
    options.use_start_desk = true;
    options.start_desk = SimonDeskFromScenario(loaded.scenario, final_layout);
    if (Status s = CheckSimonDesk(options.start_desk, options.world); !s.ok()) {
      std::fprintf(stderr, "heed simon-sim: %s: the %s desk is not one Simon can start from: %s\n",
                   scenario_path.c_str(), final_layout ? "final" : "initial", s.message().c_str());
      return 1;
    }
  }
  if (!quiet) {
    options.log = [](const std::string& line) {
      std::fprintf(stderr, "simon-sim: %s\n", line.c_str());
      std::fflush(stderr);
    };
  }
  int argc = 1;
  char name[] = "heed";
  char* argv[] = {name, nullptr};
  QCoreApplication app(argc, argv);
  SimonServer server(options);
  if (Status s = server.Listen(); !s.ok()) {
    std::fprintf(stderr, "heed simon-sim: %s\n", s.message().c_str());
    return 1;
  }
  std::printf("simon-sim: listening on %s\n", server.url().c_str());
  std::fflush(stdout);
  return app.exec();
}

}  // namespace heed::app
