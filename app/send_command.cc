// `heed send`: sends an approved task script to the robot over rosbridge v2
// and follows it step by step.

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <QCoreApplication>

#include "app/command_list.h"
#include "app/option_values.h"
#include "engine/robot/robot_link.h"
#include "engine/robot/rosbridge.h"
#include "engine/task/task_script.h"

namespace heed::app {
namespace {

// Exit statuses, one per failure class (docs/robot-link.md).
constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;
constexpr int kExitUnreachable = 3;
constexpr int kExitConnectionLost = 4;
constexpr int kExitRefused = 5;
constexpr int kExitMalformed = 6;
constexpr int kExitTimeout = 7;
constexpr int kExitCanceled = 8;
constexpr int kExitBridgeFailure = 9;
constexpr int kExitCancelNotConfirmed = 10;
constexpr int kExitCancelTooLate = 11;

void PrintSendHelp() {
  std::printf(
      "usage: heed send TASK --robot ws://HOST:PORT [--dry-run] [--timeout S]\n\n"
      "Sends the task script TASK (.json: heed-task/1; other names: the text form) to\n"
      "the robot over rosbridge v2 as a goal of /simon/execute_task and prints each\n"
      "step's progress; with --dry-run asks /simon/check_task whether the robot can\n"
      "do it, moving nothing. Ctrl-C cancels a running task.\n\n"
      "options:\n"
      "  --robot URL    the robot's rosbridge server (required), e.g. ws://127.0.0.1:9090\n"
      "  --dry-run      check only\n"
      "  --timeout S    longest wait for any reply (default 10 s)\n"
      "  --attempts N   connection attempts (default 3)\n\n"
      "exit status:\n"
      "  0  the robot carried out the task (or, with --dry-run, can)\n"
      "  1  the robot failed for another reason\n"
      "  2  usage, or TASK does not read\n"
      "  3  robot unreachable\n"
      "  4  connection lost mid-task\n"
      "  5  a step refused, with the robot's reason (--dry-run: a step it cannot do)\n"
      "  6  malformed or unexpected reply\n"
      "  7  no reply within the timeout (Heed then asks the robot to cancel)\n"
      "  8  canceled: the robot confirmed it, after the step the message names\n"
      "  9  the robot's rosbridge server could not run the goal, with its reason\n"
      "     (no action server, goal rejected by a busy robot, heed_interfaces missing)\n"
      " 10  cancel not confirmed: no result within the wait; the robot may still move\n"
      " 11  cancel too late: the robot had carried out every step\n");
}

int ExitFor(LinkStatus status) {
  switch (status) {
    case LinkStatus::kOk:
      return kExitOk;
    case LinkStatus::kBadRequest:
      return kExitUsage;
    case LinkStatus::kUnreachable:
      return kExitUnreachable;
    case LinkStatus::kConnectionLost:
      return kExitConnectionLost;
    case LinkStatus::kRefused:
      return kExitRefused;
    case LinkStatus::kMalformedReply:
      return kExitMalformed;
    case LinkStatus::kTimeout:
      return kExitTimeout;
    case LinkStatus::kCanceled:
      return kExitCanceled;
    case LinkStatus::kFailed:
      return kExitFailed;
    case LinkStatus::kBridgeFailure:
      return kExitBridgeFailure;
    case LinkStatus::kCancelNotConfirmed:
      return kExitCancelNotConfirmed;
    case LinkStatus::kCancelTooLate:
      return kExitCancelTooLate;
  }
  return kExitFailed;
}

RobotLink* g_link = nullptr;

// Cancel() only stores an atomic flag, which a signal handler may do.
void OnInterrupt(int) {
  if (g_link) g_link->Cancel();
}

}  // namespace

int RunSend(const std::vector<std::string>& args) {
  std::string task_path;
  RobotLinkOptions options;
  bool dry_run = false;
  for (ArgumentCursor in(args); in.Next();) {
    const std::string& a = in.arg();
    if (a == "--help" || a == "-h") {
      PrintSendHelp();
      return kExitOk;
    } else if (a == "--robot") {
      options.url = in.Value();
    } else if (a == "--dry-run") {
      dry_run = true;
    } else if (a == "--timeout" || a == "--attempts") {
      const std::string v = in.Value();
      try {
        size_t used = 0;
        const double d = std::stod(v, &used);
        if (used != v.size() || !(d > 0)) throw std::invalid_argument(v);
        if (a == "--timeout")
          options.reply_timeout_s = d;
        else
          options.connect_attempts = static_cast<int>(d);
      } catch (const std::exception&) {
        std::fprintf(stderr, "heed send: %s expects a positive number, got '%s'\n", a.c_str(), v.c_str());
        return kExitUsage;
      }
    } else if (a.rfind("--", 0) == 0) {
      return UnknownOption("send", a);
    } else if (task_path.empty()) {
      task_path = a;
    } else {
      std::fprintf(stderr, "heed send: more than one TASK ('%s' and '%s')\n", task_path.c_str(), a.c_str());
      return kExitUsage;
    }
  }
  if (task_path.empty() || options.url.empty()) {
    std::fprintf(stderr, "heed send: needs TASK and --robot ws://HOST:PORT (see --help)\n");
    return kExitUsage;
  }
  std::string error;
  if (!options.Check(&error)) {
    std::fprintf(stderr, "heed send: %s\n", error.c_str());
    return kExitUsage;
  }
  // A file larger than a rosbridge message cannot go out as one; refused
  // before it is read (a task script of a real desk is a few kilobytes).
  {
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(task_path, ec);
    if (!ec && static_cast<long long>(bytes) > rosbridge::kMaxMessageBytes) {
      std::fprintf(
          stderr,
          "heed send: %s: %llu bytes, over the %lld a rosbridge message may carry (max_message_size)\n",
          task_path.c_str(), static_cast<unsigned long long>(bytes), rosbridge::kMaxMessageBytes);
      return kExitUsage;
    }
  }
  const TaskScriptResult read = ReadTaskScriptFile(task_path);
  if (!read.status.ok()) {
    std::fprintf(stderr, "heed send: %s\n", read.status.message().c_str());
    return kExitUsage;
  }
  int argc = 1;
  char name[] = "heed";
  char* argv[] = {name, nullptr};
  QCoreApplication app(argc, argv);
  RobotLink link(options);
  g_link = &link;
  std::signal(SIGINT, OnInterrupt);
  int status = kExitOk;
  if (dry_run) {
    const CheckResult r = link.Check(read.task);
    std::printf("%s on %s: %s\n", task_path.c_str(), options.url.c_str(), r.message.c_str());
    status = ExitFor(r.status);
  } else {
    const size_t n = read.task.steps.size();
    std::printf("sending %s (%zu steps) to %s\n", task_path.c_str(), n, options.url.c_str());
    std::fflush(stdout);
    const SendResult r = link.Send(read.task, [](const StepProgress& p) {
      std::printf("  step %d/%d %-20s %s\n", p.step, p.total, p.action.c_str(), p.state.c_str());
      std::fflush(stdout);
    });
    if (r.ok()) {
      std::printf("done: %s\n", r.message.c_str());
      if (r.has_desk) {
        std::printf("final desk:");
        for (const DeskBlock& b : r.desk.blocks) std::printf(" %d@(%.3f, %.3f)", b.id, b.x_m, b.y_m);
        std::printf("\n");
      }
    } else {
      std::fprintf(stderr, "heed send: %s: %s\n", LinkStatusName(r.status), r.message.c_str());
    }
    status = ExitFor(r.status);
  }
  std::signal(SIGINT, SIG_DFL);
  g_link = nullptr;
  return status;
}

}  // namespace heed::app
