// Which reader a capture file needs, decided from its content first and its extension second
// (a C3D's second byte is 0x50; a TRC starts with "PathFileType"; BVH with "HIERARCHY").
#pragma once

#include <string>

#include "marker_take.hpp"

namespace mimic {

enum class CaptureKind { c3d, trc, skeleton, unknown };

// Looks at the first bytes and the extension. Throws FormatError when the file cannot be opened.
CaptureKind detect_capture_kind(const std::string& path);

// Reads a marker file (C3D or TRC) whatever its extension; FormatError for anything else.
MarkerTake read_marker_file(const std::string& path);

}  // namespace mimic
