#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace heed {

// Reading and writing one rosbridge v2 message, the same way on both sides
// of the link (RobotLink, SimonServer).

// Parses one WebSocket message; false with the reason when it is not a
// rosbridge message: too large (rosbridge::kMaxMessageBytes), not JSON, not
// an object, or no string "op". Never throws.
bool ParseRosbridgeMessage(const std::string& text, nlohmann::json* out, std::string* why);

// The message as a WebSocket text (compact JSON). Never throws: a string
// that is not UTF-8 (a client's bytes quoted in a reason, a parser's message
// cut inside a UTF-8 sequence) is written with U+FFFD in place of the bad
// bytes, so the text is always valid UTF-8 JSON.
std::string WriteRosbridgeMessage(const nlohmann::json& message);

// m[key] when it is a string, else "".
std::string JsonString(const nlohmann::json& m, const char* key);

// At most `max_bytes` of `text`, cut back to a UTF-8 character boundary,
// with "..." when cut: for quoting a peer's text in a message.
std::string Excerpt(const std::string& text, size_t max_bytes);

}  // namespace heed
