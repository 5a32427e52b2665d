// Atomic output: write everything to a temporary file beside the target, then rename it over the
// target, so an interrupted or failed run never leaves a half-written file behind.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace mimic {

// Calls `write` with a stream on "<path>.tmp-<pid>-<n>" (unique_sibling); on success flushes, checks the stream and
// renames onto `path`. On any failure (exception from `write`, I/O error) removes the temporary
// file and throws FormatError naming `path`.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace mimic
