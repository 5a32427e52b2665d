// The HN model of a skeleton take from its joint centres (issue 3, item 5): the joints become
// points (samples/skeletons/joint_points.json: joint centres, plus points 0.1 m ahead of and
// beside the head, chest and pelvis carried by those joints' frames), and the points go through
// the same calibration and HN code as markers (build_human_take, no cleaning: the points are
// exact). So a Y-up BVH lands in the same floor frame (x forward, z up, feet on the y axis) as a
// Z-up C3D, and the HN of a skeleton is comparable element by element with the HN of markers.
#pragma once

#include <string>

#include "formats/marker_take.hpp"
#include "formats/skeleton_take.hpp"
#include "src/hn/hn_take.hpp"
#include "src/hn/skeleton_map.hpp"

namespace mimic::hn {

struct SkeletonHnOptions {
    std::string skeleton_map;            // built-in name or JSON file; empty: chosen or guessed
    bool drop_tpose = true;              // drop the leading T-pose of CMU conversions
    CalibrationOptions calibration;      // target_height_m = robot height (0: no scaling)
    // As for markers, the standing posture defines "forward" for the head, chest and waist (the
    // thesis's standard posture looks forward): the joints' directions are anatomical (the rest
    // pose's forward), but a performer stands with the head bowed or turned by 10-20 degrees in
    // CMU 01_01 and Boxing_Toes, and that offset is removed (and reported in the notes). Off: the
    // anatomical directions as they are.
    HnOptions hn;
};

// The profile and placement of the joint points (built in).
const MarkerSetProfile& skeleton_joint_profile();

// The joint points of every frame (in the take's frame, metres).
MarkerTake skeleton_joint_points(const SkeletonTake& take, const SkeletonMap& map);

// The human side of a skeleton take: HumanTake::markers holds the calibrated joint points.
HumanTake skeleton_human_take(SkeletonTake take, const SkeletonHnOptions& options = {});

}  // namespace mimic::hn
