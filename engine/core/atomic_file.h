#pragma once

#include <string>

#include "engine/core/status.h"

namespace heed {

// Writes `contents` to `path` whole or not at all: into a temporary file
// beside it, flushed to disk, then renamed over `path`, so a reader (or a
// crash) never sees half a file. On failure nothing is left behind and the
// message names the file and the reason.
Status WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace heed
