// C3D reader (https://www.c3d.org, "The C3D File Format User Guide"; pitfalls in
// ../shared/docs/REFERENCE.md section 7): Intel, DEC and MIPS processors, int16 and float
// storage, LABELS/LABELS2..., subject prefixes, computed points kept apart from markers,
// residual-word and Cortex (9999999) missing samples, truncated files.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "marker_take.hpp"

namespace mimic {

// Reads a C3D file into metres. Throws FormatError (one line, naming the file) on a file that
// cannot be decoded; recoverable problems (truncation) become provenance.warnings.
MarkerTake read_c3d(const std::string& path);

// The same from bytes in memory; `name` is used in messages (tests and fuzzing).
MarkerTake read_c3d_bytes(std::span<const std::uint8_t> bytes, const std::string& name);

}  // namespace mimic
