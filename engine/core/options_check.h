#pragma once

#include <stdexcept>
#include <string>

namespace heed {

// Throws std::invalid_argument with the reason when an options struct's
// Check() fails; constructors of components call this so a misconfigured
// component never runs (house style: the reason names the field).
template <typename Options>
void CheckOptionsOrThrow(const Options& options, const char* component) {
  std::string error;
  if (!options.Check(&error)) {
    throw std::invalid_argument(std::string(component) + ": " + error);
  }
}

}  // namespace heed
