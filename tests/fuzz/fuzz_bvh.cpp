// Fuzz target: bytes -> read_skeleton_bytes(hint "bvh") -> assimp's BVH importer behind the
// reader's pre-scan. Every input must either give a FormatError or a take whose world poses are
// finite at every frame; anything else (crash, other exception, NaN) is a finding.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "formats/format_error.hpp"
#include "formats/skeleton_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    mimic::SkeletonReadOptions options;
    options.max_samples = 2'000'000;  // keep each input cheap
    try {
        const mimic::SkeletonTake take = mimic::read_skeleton_bytes({data, size}, "bvh", "fuzz.bvh", options);
        mimic::SkeletonPose pose = take.world_pose(0);
        for (std::size_t f = 0; f < take.frame_count(); ++f) {
            take.world_pose(f, pose.positions, pose.orientations);
            for (std::size_t j = 0; j < take.joint_count(); ++j)
                if (!pose.positions[j].allFinite() || !pose.orientations[j].coeffs().allFinite()) std::abort();
        }
    } catch (const mimic::FormatError&) {
    }
    return 0;
}
