// A cheap structural check of BVH text before assimp parses it (REFERENCE.md section 7: HIERARCHY
// with ROOT/JOINT/End Site, OFFSET, CHANNELS in a per-joint order, then MOTION with Frames, Frame
// Time and one line of values per frame).
//
// Why: assimp's BVH importer recurses once per nesting level, reserves Frames x channels values
// up front from the header and silently drops position channels unless a joint has exactly six
// channels. Refusing such files here turns crashes and silent data loss into one-line messages.
// The scan also keeps what assimp does not expose: the channel order as written, the exact
// frame-time text and the number of values present.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace mimic {

struct BvhScanJoint {
    std::string name;
    int parent = -1;
    bool end_site = false;
    std::vector<std::string> channels;  // as written, e.g. {"Zrotation", "Yrotation", "Xrotation"}
};

struct BvhScan {
    std::vector<BvhScanJoint> joints;   // depth first, End Sites included
    std::size_t channel_count = 0;      // values per frame
    std::size_t frames = 0;             // the "Frames:" line
    double frame_time_s = 0.0;          // the "Frame Time:" line
    std::size_t values_after_frames = 0;  // extra values beyond frames x channel_count
    std::vector<std::string> warnings;
};

struct BvhScanLimits {
    std::size_t max_depth = 256;         // nesting of JOINT blocks
    std::size_t max_joints = 10000;
    std::size_t max_samples = 50'000'000;  // frames x joints
};

// Throws FormatError(name, ...) when the text is not a BVH file assimp can read faithfully.
BvhScan scan_bvh(std::string_view text, const std::string& name, const BvhScanLimits& limits = {});

}  // namespace mimic
