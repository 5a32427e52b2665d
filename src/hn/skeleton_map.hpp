// Skeleton maps: which joint of a skeleton take plays which anatomical role (pelvis, chest, head,
// shoulder, elbow, wrist, hip, knee, ankle, toe). Named skeletons are data (samples/skeletons/*.json,
// e.g. cmu_bvh.json for CMU's BVH conversions); any other skeleton is guessed from its joint names
// and its tree (the elbow by name, the shoulder its parent, the chest the joint where both arms
// meet...), so Boxing_Toes's LeftShoulder/LeftElbow works as well as CMU's LeftArm/LeftForeArm.
//
// The map also fixes the body axes of the rest pose (forward, left, up), from which the HN
// directions and the virtual markers' offsets are expressed in each joint's frame.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "formats/skeleton_take.hpp"

namespace mimic::hn {

enum class SkeletonRole : std::uint8_t {
    pelvis, chest, neck, head,
    left_shoulder, left_elbow, left_wrist,
    right_shoulder, right_elbow, right_wrist,
    left_hip, left_knee, left_ankle, left_toe,
    right_hip, right_knee, right_ankle, right_toe,
    count
};
inline constexpr std::size_t kSkeletonRoleCount = static_cast<std::size_t>(SkeletonRole::count);

std::string_view skeleton_role_name(SkeletonRole r);
// The role of a name, or SkeletonRole::count.
SkeletonRole skeleton_role_from_name(std::string_view name);

struct SkeletonProfile {
    std::string name;
    std::string title;
    std::string source;
    std::array<std::string, kSkeletonRoleCount> joints;  // role -> joint name
};

SkeletonProfile parse_skeleton_profile(std::string_view json_text, const std::string& source);
// The profiles shipped in samples/skeletons (compiled in).
const std::vector<SkeletonProfile>& builtin_skeleton_profiles();

struct SkeletonMap {
    std::string name;                               // profile name, or "guessed"
    std::array<int, kSkeletonRoleCount> joint{};    // role -> joint index
    int head_top = -1;                              // end site above the head, -1 if none
    int left_toe_tip = -1, right_toe_tip = -1;      // end sites of the toes, -1 if none
    // Body axes of the rest pose in the take's frame, columns forward, left, up (orthonormal,
    // right-handed): left from the right hip to the left hip, up from the pelvis to the head.
    Eigen::Matrix3d rest_axes = Eigen::Matrix3d::Identity();
    std::vector<std::string> notes;                 // how the map was found, for reports

    int operator[](SkeletonRole r) const { return joint[std::size_t(r)]; }
};

// The map of a take: the profile named `profile` (built-in name or JSON file), or, when empty, the
// first built-in profile whose joints all exist, else a guess from the joint names and tree.
// Throws FormatError(take file, ...) naming the roles that could not be found.
SkeletonMap map_skeleton(const SkeletonTake& take, const std::string& profile = "");

// The guess alone (exposed for tests): roles from name patterns and the tree.
SkeletonMap guess_skeleton_map(const SkeletonTake& take);

}  // namespace mimic::hn
