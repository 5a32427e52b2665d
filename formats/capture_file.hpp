// Which reader a capture file needs, decided from its content first and its extension second
// (a C3D's second byte is 0x50; a TRC starts with "PathFileType"; BVH with "HIERARCHY").
#pragma once

#include <string>

#include "marker_take.hpp"

namespace mimic {

enum class CaptureKind { c3d, trc, skeleton, unknown };

// Looks at the first bytes and the extension. Throws FormatError when the file cannot be opened.
CaptureKind detect_capture_kind(const std::string& path);

// The file name's extension, lower case, with its dot ("take.C3D" -> ".c3d"; "" without one).
std::string lower_extension(const std::string& path);

// Whether the name says marker take (.c3d or .trc, any case): what a folder scan takes.
bool has_marker_extension(const std::string& path);

// Reads a marker file (C3D or TRC) whatever its extension; FormatError for anything else.
MarkerTake read_marker_file(const std::string& path);

}  // namespace mimic
