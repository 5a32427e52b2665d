// Skeleton take reader: BVH, FBX and anything else assimp 5.2 imports with a node hierarchy and an
// animation. Assimp is the parser; this layer checks its result (key counts and times, finite
// values), collapses the "$AssimpFbx$" helper nodes of FBX pivots into their joint, converts to
// metres, and reports a leading CMU T-pose (see skeleton_analysis.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "skeleton_take.hpp"

namespace mimic {

struct SkeletonReadOptions {
    double to_metres = 0.0;          // > 0: explicit factor; 0: FBX UnitScaleFactor, else guessed from height
    unsigned animation = 0;          // which of the file's animations to read
    bool fbx_preserve_pivots = false;  // ask assimp for "$AssimpFbx$" pivot nodes (collapsed anyway)
    std::size_t max_samples = 50'000'000;  // frames x joints refused above this, before allocating
};

// Reads a skeleton take. Throws FormatError("<path>: problem") for a missing file, a file that is
// not a skeleton take (no animation, no hierarchy), zero frames or assimp's own error.
SkeletonTake read_skeleton(const std::string& path, const SkeletonReadOptions& options = {});

// The same from bytes in memory. `hint` is the format extension ("bvh", "fbx"); `name` is used in
// messages and provenance (tests and fuzzing).
SkeletonTake read_skeleton_bytes(std::span<const std::uint8_t> bytes, const std::string& hint,
                                 const std::string& name, const SkeletonReadOptions& options = {});

}  // namespace mimic
