// C3D writer: the standard layout (C3D User Guide): block 1 header, parameter blocks from block 2,
// then the data blocks. Markers and computed points (with their POINT:ANGLES ... lists, so a reader
// tells them apart), analog channels, events, subject prefix, frame counts beyond 65535 through
// TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD. Any processor type (Intel, DEC, MIPS) and either
// storage (4-byte reals, or int16 multiples of POINT:SCALE). Residual words: -1 missing, 0 for a
// sample the cleaning stage filled (MarkerTake::filled; C3D's "result of interpolation"), 1 for a
// measured one, so the fills read back as fills. Used by tests to make DEC and MIPS files from a
// known Intel one, by `mimic synth-markers`, and by `mimic clean` to export cleaned takes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "c3d_bytes.hpp"
#include "marker_take.hpp"

namespace mimic {

enum class C3dStorage { float32, int16 };

struct C3dWriteOptions {
    c3d::Processor processor = c3d::Processor::intel;
    C3dStorage storage = C3dStorage::float32;
    double scale = 0.1;          // file units per int16 step (int16 storage; |scale| for float residuals)
    std::string units = "mm";    // "mm", "cm" or "m"
};

// The file's bytes. Throws FormatError naming `name` for what C3D cannot hold: more than 65535
// points, a value outside int16 x scale or outside DEC's range, labels longer than 255 characters.
std::vector<std::uint8_t> encode_c3d(const MarkerTake& take, const C3dWriteOptions& options, const std::string& name = "c3d");

// Writes atomically (see atomic_file.hpp).
void write_c3d(const MarkerTake& take, const std::string& path, const C3dWriteOptions& options = {});

}  // namespace mimic
