// libFuzzer target: RobotLink's reply reader (engine/robot/bridge_reply.cc),
// what comes back from a robot's rosbridge server. One input is one
// WebSocket text message, read as a message about the goal "g1" and as one
// about the dry run "s1". Besides the sanitizers: the reader never throws (an
// exception out of the socket's slot would end `heed send` or the teaching
// station), a malformed message says why, and a result it accepts carries a
// desk that is written back as JSON without throwing.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/robot/bridge_reply.h"
#include "engine/robot/rosbridge_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const heed::GoalReply g = heed::ReadGoalReply(text, "g1");
  if (g.kind == heed::GoalReply::Kind::kMalformed && g.text.empty()) {
    std::fprintf(stderr, "ReadGoalReply: a malformed reply without a reason\n");
    std::abort();
  }
  if (g.kind == heed::GoalReply::Kind::kResult && g.has_desk) (void)heed::TaskDeskToJson(g.desk);
  // What the link shows of it goes out as JSON (the teaching station's log,
  // a test's report): never throws, whatever bytes the robot sent.
  (void)heed::WriteRosbridgeMessage(
      nlohmann::json{{"why", g.text}, {"message", g.message}, {"action", g.progress.action}});
  const heed::ServiceReply s = heed::ReadServiceReply(text, "s1");
  if (s.kind == heed::ServiceReply::Kind::kMalformed && s.text.empty()) {
    std::fprintf(stderr, "ReadServiceReply: a malformed reply without a reason\n");
    std::abort();
  }
  (void)heed::WriteRosbridgeMessage(nlohmann::json{{"why", s.text}, {"reason", s.reason}});
  return 0;
}
