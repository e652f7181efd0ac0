#pragma once

#include <string>
#include <utility>

namespace heed {

// Outcome of an operation that can fail for reasons a person can act on
// (a file that does not parse, a camera that gives no frames, a tag not
// seen). Programmer errors throw instead; expected failures come back as a
// Status with a message that says what and where.
class Status {
 public:
  Status() = default;
  static Status Ok() { return Status(); }
  static Status Error(std::string message) { return Status(std::move(message)); }

  bool ok() const { return ok_; }
  const std::string& message() const { return message_; }

 private:
  explicit Status(std::string message) : ok_(false), message_(std::move(message)) {}
  bool ok_ = true;
  std::string message_;
};

}  // namespace heed
