// TRC reader (OpenSim and MotionAnalysis variants; REFERENCE.md section 7): tab or space
// separated, CRLF, empty cells or NaN (any case) for missing values, mm/cm/m, optional blank
// line after the header; the rate comes from the header, not from the rounded time column.
#pragma once

#include <string>
#include <string_view>

#include "marker_take.hpp"

namespace mimic {

MarkerTake read_trc(const std::string& path);
MarkerTake parse_trc(std::string_view text, const std::string& name);

}  // namespace mimic
