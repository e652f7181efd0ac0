// libFuzzer target: simon-sim's message handler (engine/robot/simon_server.cc),
// what a client sends to `heed simon-sim`. One input is one WebSocket text
// message, handed to two in-process Simons through the reader a WebSocket
// client's messages take (SimonServer::Receive):
//   - as rosbridge is by default (one reader per client), alone;
//   - lenient, with a goal per thread, while a goal "g" of the same client
//     runs (so a cancel, a busy rejection or a second goal meet a live one).
// Each runs until idle (step time 0). Besides the sanitizers: no exception
// leaves the handler, and every reply is a rosbridge message that parses
// (valid UTF-8 JSON with a string "op").

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <QCoreApplication>
#include <QEventLoop>

#include "engine/robot/rosbridge.h"
#include "engine/robot/rosbridge_json.h"
#include "engine/robot/simon_server.h"

namespace {

QCoreApplication* g_app = nullptr;
heed::SimonServer* g_shared = nullptr;
heed::SimonServer* g_lenient = nullptr;
std::string g_goal;  // the running goal's message

heed::SimonServer* NewSimon(bool lenient) {
  heed::SimonServerOptions o;
  o.port = 0;
  o.step_time_s = 0;
  o.lenient = lenient;
  o.bridge_threads = lenient ? heed::SimonServerOptions::BridgeThreads::kNew
                             : heed::SimonServerOptions::BridgeThreads::kShared;
  return new heed::SimonServer(o);
}

void RequireRosbridgeReply(const std::string& reply) {
  nlohmann::json m;
  std::string why;
  if (!heed::ParseRosbridgeMessage(reply, &m, &why)) {
    std::fprintf(stderr, "simon-sim sent a reply that is not a rosbridge message (%s): %s\n", why.c_str(),
                 heed::Excerpt(reply, 200).c_str());
    std::abort();
  }
}

// Runs the event loop until the server is idle; a goal of the input's
// making is bounded by its steps (64 KiB of input).
void RunUntilIdle(heed::SimonServer* server) {
  for (long i = 0; i < 10000000 && !server->idle(); ++i) {
    QCoreApplication::processEvents(QEventLoop::AllEvents);
  }
  if (!server->idle()) {
    std::fprintf(stderr, "simon-sim did not come to rest\n");
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  static int argc = 1;
  static char name[] = "simon_message_fuzzer";
  static char* argv[] = {name, nullptr};
  g_app = new QCoreApplication(argc, argv);
  g_shared = NewSimon(false);
  g_lenient = NewSimon(true);
  const std::string task =
      R"({"format":"heed-task/1","name":"t","desk":{"blocks":[{"id":1,"size":0.06,"position":[0.15,0.05]},)"
      R"({"id":4,"size":0.06,"position":[-0.3,0.05]}]},"registered":[],"steps":[)"
      R"({"action":"moveUp","args":[1]},{"action":"moveLeft","args":[1]},{"action":"placeRightOf","args":[1,4]}]})";
  g_goal = heed::WriteRosbridgeMessage(nlohmann::json{{"op", "send_action_goal"},
                                                      {"id", "g"},
                                                      {"action", heed::rosbridge::kExecuteTaskAction},
                                                      {"action_type", heed::rosbridge::kExecuteTaskType},
                                                      {"args", {{"task_json", task}}},
                                                      {"feedback", true}});
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> replies;
  auto collect = [&replies](const std::string& r) { replies.push_back(r); };

  const int a = g_shared->OpenLocalClient(collect);
  g_shared->Receive(a, text);
  RunUntilIdle(g_shared);
  g_shared->CloseLocalClient(a);

  const int b = g_lenient->OpenLocalClient(collect);
  g_lenient->Receive(b, g_goal);
  g_lenient->Receive(b, text);
  RunUntilIdle(g_lenient);
  g_lenient->CloseLocalClient(b);

  for (const std::string& r : replies) RequireRosbridgeReply(r);
  return 0;
}
