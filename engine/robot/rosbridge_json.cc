#include "engine/robot/rosbridge_json.h"

#include "engine/robot/rosbridge.h"

namespace heed {

bool ParseRosbridgeMessage(const std::string& text, nlohmann::json* out, std::string* why) {
  if (static_cast<long long>(text.size()) > rosbridge::kMaxMessageBytes) {
    *why = "a message of " + std::to_string(text.size()) + " bytes, over the limit of " +
           std::to_string(rosbridge::kMaxMessageBytes) + " (max_message_size)";
    return false;
  }
  try {
    *out = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // The parser's message quotes the bytes it stopped at, which may cut a
    // UTF-8 sequence: WriteRosbridgeMessage repairs that when it is sent on.
    *why = std::string("not JSON (") + e.what() + "): " + Excerpt(text, 80);
    return false;
  }
  if (!out->is_object() || !out->contains("op") || !(*out)["op"].is_string()) {
    *why = "not a rosbridge message (no string \"op\"): " + Excerpt(text, 80);
    return false;
  }
  return true;
}

std::string WriteRosbridgeMessage(const nlohmann::json& message) {
  return message.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string JsonString(const nlohmann::json& m, const char* key) {
  if (!m.is_object()) return std::string();
  const auto it = m.find(key);
  return it != m.end() && it->is_string() ? it->get<std::string>() : std::string();
}

std::string Excerpt(const std::string& text, size_t max_bytes) {
  if (text.size() <= max_bytes) return text;
  size_t n = max_bytes;
  // Back off continuation bytes (10xxxxxx) and the lead byte they follow.
  while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;
  return text.substr(0, n) + "...";
}

}  // namespace heed
