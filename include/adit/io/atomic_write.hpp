#pragma once
// Crash-safe output: a file is written beside its target under a temporary name, flushed
// to disk and renamed over the target, so that a crash, a kill or a failed write leaves
// the previous file (or none), never part of a new one.

#include <filesystem>
#include <functional>
#include <ostream>

namespace adit::io {

/// Writes `path` with `write`. A target that exists and is not a regular file (a device
/// such as /dev/stdout, a FIFO) is written in place. Throws WriteError naming the path and
/// the system's reason (no space, not a directory, file too large, ...); an exception from
/// `write` passes through. Either way the target is untouched and the temporary removed.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& write);

}  // namespace adit::io
