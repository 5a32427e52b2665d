#include "capture_file.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "c3d_reader.hpp"
#include "format_error.hpp"
#include "trc_reader.hpp"

namespace mimic {

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

bool has_marker_extension(const std::string& path) {
    const std::string e = lower_extension(path);
    return e == ".c3d" || e == ".trc";
}

CaptureKind detect_capture_kind(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw FormatError(path, "is a directory, not a capture file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FormatError(path, "cannot open file");
    std::array<char, 64> head{};
    in.read(head.data(), head.size());
    const std::string text(head.data(), std::size_t(in.gcount()));

    // Skip a UTF-8 byte-order mark and leading white space for the text formats.
    std::size_t start = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
    while (start < text.size() && std::isspace(static_cast<unsigned char>(text[start]))) ++start;
    if (text.compare(start, 12, "PathFileType") == 0) return CaptureKind::trc;
    if (text.compare(start, 9, "HIERARCHY") == 0) return CaptureKind::skeleton;
    if (text.size() >= 2 && static_cast<unsigned char>(text[1]) == 0x50) return CaptureKind::c3d;

    const std::string ext = lower_extension(path);
    if (ext == ".c3d") return CaptureKind::c3d;
    if (ext == ".trc") return CaptureKind::trc;
    if (ext == ".bvh" || ext == ".fbx" || ext == ".dae" || ext == ".gltf" || ext == ".glb") return CaptureKind::skeleton;
    return CaptureKind::unknown;
}

MarkerTake read_marker_file(const std::string& path) {
    switch (detect_capture_kind(path)) {
        case CaptureKind::c3d: return read_c3d(path);
        case CaptureKind::trc: return read_trc(path);
        case CaptureKind::skeleton:
            throw FormatError(path, "is a skeleton take (BVH/FBX), not a marker file; use a skeleton command "
                                    "or `mimic synth-markers` to place markers on it");
        case CaptureKind::unknown: break;
    }
    throw FormatError(path, "unknown capture format (expected C3D, TRC, BVH or FBX by content or extension)");
}

}  // namespace mimic
