#pragma once

#include <string>

#include "engine/core/status.h"

namespace heed {

// Writes `contents` to `path` whole or not at all: into a temporary file
// beside it (a name unique to this process, thread and call, so two threads
// writing the same path never share one), flushed to disk, renamed over
// `path`, and the folder flushed so the rename itself survives a power
// loss. A reader (or a crash) never sees half a file. On failure nothing is
// left behind and the message names the file and the reason.
Status WriteFileAtomically(const std::string& path, const std::string& contents);

// The temporary name WriteFileAtomically uses for `path` on this call
// (exposed for tests): path + ".tmp." + pid + "." + a per-process counter.
std::string AtomicTempName(const std::string& path);

// fsync of a file or a folder (a folder's entries: a rename or a new file
// in it), so what was written survives a crash or power loss.
Status SyncPath(const std::string& path);

// The folder a path is in ("." for a bare file name).
std::string ParentFolder(const std::string& path);

}  // namespace heed
