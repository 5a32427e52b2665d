// The header of a TRC file (REFERENCE.md section 7), lines 1 to 5:
//   1  PathFileType  4  (X/Y/Z)  <file name>
//   2  DataRate CameraRate NumFrames NumMarkers Units OrigDataRate OrigDataStartFrame OrigNumFrames
//   3  the values of the line-2 keys, matched by key name (files reorder and add keys)
//   4  Frame#  Time  <name>  ""  ""  <name>  ""  "" ...
//   5  ""  ""  X1  Y1  Z1  X2 ...         (optional in practice: some exporters omit it)
// Internal to the TRC reader; exposed for its tests and fuzz target only through parse_trc.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "text_cells.hpp"

namespace mimic::trc {

struct Header {
    double rate_hz = 0.0;                           // DataRate (CameraRate if DataRate is absent)
    std::optional<unsigned long long> num_frames;   // NumFrames as declared, if present
    std::string units;                              // Units as written ("mm", "meters", ...)
    double to_metres = 1.0;
    std::vector<std::string> names;                 // marker names from line 4
    std::map<std::string, std::string> metadata;    // every line-1..3 field, by key
    std::vector<std::string> warnings;
};

// Reads lines 1 to 4 (and 5 when it holds the X1 Y1 Z1 labels) from `lines`, leaving the cursor
// before the first data line. `first_data_line` receives line 5 when it is data rather than
// labels (it is then the first row). Throws FormatError("name", "line N: ...") on a bad header.
Header read_header(text::LineCursor& lines, const std::string& name, std::optional<std::string_view>& first_data_line);

// Metres per unit for a TRC Units value (mm, cm, m and their spelled-out forms, any case), or
// nullopt for an unknown unit.
std::optional<double> metres_per_unit(std::string_view units);

}  // namespace mimic::trc
