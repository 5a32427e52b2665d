// A URDF character built from a skeleton take, for the character validation of the thesis's
// chapter 3: the performer's own skeleton becomes a "robot" whose true joint motion is known, so a
// retargeting onto it can be scored against the original angles (thesis table 3.2) and HN
// properties (table 3.3), and a copy with other limb lengths shows what the method does with other
// proportions.
//
// Construction (docs/validate-character.md):
// - Roles. Which joint is the head, a wrist, an ankle... comes from the skeleton map
//   (src/hn/skeleton_map.hpp), the same one the HN model of a skeleton and synth-markers use.
// - Frames. The skeleton file's axes are turned into the character frame (x forward, y left, z up)
//   by the rotation C = SkeletonMap::rest_axes^T (up from the pelvis to the head, left from the
//   right hip to the left hip). Every URDF link frame equals C applied to the joint's rest frame, so at q = 0 the
//   character stands in its rest (bind) pose.
// - Joints. A skeleton joint with rotation channels "A B C" (BVH order, R = R_A R_B R_C) becomes three
//   revolute joints "<name>_a", "_b", "_c" in that order about C e_A, C e_B, C e_C, the first carrying
//   the rest offset; the last child link carries the joint's own name. The root is the floating base.
//   Each joint's range is the range the take itself shows, widened by limit_margin_deg (and always
//   holding the rest pose): a performer's own range of motion, as the thesis's solver kept its
//   character within joint limits (section 3.3.2).
// - Masses. de Leva (1996) segment mass fractions of a 70 kg adult by default; each segment a rod
//   from the joint to its children, so the CoM and inertias are plausible, not measured.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "formats/skeleton_take.hpp"
#include "src/hn/skeleton_map.hpp"

namespace mimic::character {

struct CharacterOptions {
    std::string name = "character";
    double arm_scale = 1.0;      // upper arm, forearm and hand lengths (thesis 3.4: x0.8)
    double leg_scale = 1.0;      // thigh, shank and foot lengths (thesis 3.4: x1.2)
    double total_mass_kg = 70.0;
    double limit_margin_deg = 20.0;  // joint ranges: the take's range widened by this much
    // The neutral posture of the HN model (HnOptions::neutral_calibration): the head, chest and
    // waist directions of the markers are calibrated to "forward" over the take's standing
    // frames [neutral_begin, neutral_end) (FloorCalibration::stand_begin/end). The map's forward
    // axes are then the links' axes that point along `neutral_forward` (the floor's forward, in
    // the file's axes: FloorCalibration::rotation^T e_x) at those frames, so that the character's
    // head looks where the HN head looks. An empty interval: the rest pose's forward.
    std::size_t neutral_begin = 0, neutral_end = 0;
    Eigen::Vector3d neutral_forward = Eigen::Vector3d::Zero();
};

struct SkeletonCharacter {
    std::string urdf;                  // URDF text
    std::string map_json;              // its robot map (docs/robot-map.md)
    std::vector<std::string> joint_names;  // URDF joint names in file order
    Eigen::Matrix3d file_to_character = Eigen::Matrix3d::Identity();  // C
    hn::SkeletonMap skeleton;              // the roles of the take's joints
    std::array<std::string, hn::kSkeletonRoleCount> role_joints;  // role -> skeleton joint (= link) name
    double height_m = 0.0;             // sole to head top in the rest pose

    const std::string& skeleton_joint_name(hn::SkeletonRole r) const { return role_joints[std::size_t(r)]; }
};

// Throws FormatError naming the take's file when a role is missing (map_skeleton) or the rest pose
// is not a standing humanoid in metres.
SkeletonCharacter build_skeleton_character(const SkeletonTake& take, const CharacterOptions& options = {});
// The same with a skeleton map found beforehand.
SkeletonCharacter build_skeleton_character(const SkeletonTake& take, const hn::SkeletonMap& skeleton,
                                           const CharacterOptions& options = {});

// The take's own motion as configurations of the character: rows are frames, columns
// [base x y z, qw qx qy qz, joint angles in character.joint_names order]. Angles are the Tait-Bryan
// decomposition of each local rotation in its channel order, unwrapped frame to frame.
Eigen::MatrixXd character_motion(const SkeletonTake& take, const SkeletonCharacter& character);

// R = R_a(t0) R_b(t1) R_c(t2) for distinct axes a, b, c in {0, 1, 2}: the middle angle in
// [-pi/2, pi/2] (the principal branch).
Eigen::Vector3d tait_bryan_angles(const Eigen::Matrix3d& R, int a, int b, int c);

}  // namespace mimic::character
