#pragma once

// Helpers shared by the libFuzzer targets (docs/fuzzing.md).

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "engine/core/status.h"

namespace heed::fuzz {

// A loader must either succeed or say what is wrong: a refusal without a
// message is the "silent empty result" the house rules forbid, so the fuzzer
// treats it as a finding (abort() makes libFuzzer save the input).
inline void RequireMessageOnError(const Status& status, const char* what) {
  if (!status.ok() && status.message().empty()) {
    std::fprintf(stderr, "%s refused the input without a message\n", what);
    std::abort();
  }
}

// One scratch folder per fuzzer process for the readers that take a path
// (calibration, session), removed at exit. TMPDIR (e.g. /dev/shm) picks
// where; scripts/fuzz.sh points it at a RAM disk when there is one.
class ScratchDir {
 public:
  ScratchDir() {
    const char* tmp = std::getenv("TMPDIR");
    std::string tmpl = std::string(tmp && *tmp ? tmp : "/tmp") + "/heed_fuzz_XXXXXX";
    if (::mkdtemp(tmpl.data()) == nullptr) {
      std::perror("mkdtemp");
      std::abort();
    }
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

inline void WriteFileOrDie(const std::string& path, const uint8_t* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    std::abort();
  }
}

}  // namespace heed::fuzz
