// TRC reader (OpenSim and MotionAnalysis variants; REFERENCE.md section 7): tab or space
// separated, CRLF, empty cells or NaN (any case) for missing values, mm/cm/m, optional blank
// line after the header; the rate comes from the header, not from the rounded time column.
//
// Decisions where files disagree with their header:
// - the Units, DataRate and counts are looked up by key name on line 2, so reordered or extra
//   keys are fine; every header field lands in provenance.metadata (also "PathFileType",
//   "PathFileType.axes", "PathFileType.name" from line 1);
// - NumMarkers must equal the number of names on line 4, else FormatError (the names decide
//   which columns belong to which marker: a disagreement means one of them is wrong);
// - fewer or more data rows than NumFrames: all rows present are read, with a warning;
// - rows with too few cells: see trc_reader.cpp (absent trailing markers are missing; a row cut
//   in the middle of a marker is an error, or dropped with a warning if it is the unterminated
//   last line of the file);
// - first_frame is the frame number of the first row; non-consecutive numbers give a warning.
// Memory is bounded by the size of the text, whatever the header claims.
#pragma once

#include <string>
#include <string_view>

#include "marker_take.hpp"

namespace mimic {

MarkerTake read_trc(const std::string& path);
MarkerTake parse_trc(std::string_view text, const std::string& name);

}  // namespace mimic
