// Writers for marker takes: TRC (OpenSim layout, millimetres by default) and a plain marker CSV
// (time, then <name>_x,<name>_y,<name>_z in metres; empty cells where missing) for other tools.
// Both write atomically (see atomic_file.hpp).
#pragma once

#include <string>

#include "marker_take.hpp"

namespace mimic {

struct TrcWriteOptions {
    std::string units = "mm";   // "mm", "cm" or "m"
    int precision = 6;          // digits after the decimal point
};

void write_trc(const MarkerTake& take, const std::string& path, const TrcWriteOptions& options = {});
void write_marker_csv(const MarkerTake& take, const std::string& path);

}  // namespace mimic
