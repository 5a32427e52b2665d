// SkeletonTake: a skeleton (joint tree) animation in SI units, the common output of the skeleton
// readers (BVH, FBX and anything else assimp imports with a node hierarchy and an animation).
//
// Conventions (stated once):
// - joints are stored parents first (parent index < own index, the root has parent -1), in
//   depth-first order of the file;
// - a joint's local transform maps its own frame into its parent's: x_parent = t + R(q) x_joint,
//   translations in metres, rotations as unit quaternions w x y z;
// - per-frame local transforms are stored flat and frame-major: frame f, joint j lives at
//   local_data()[(f * joint_count() + j) * 7 + k], k = 0..2 translation, k = 3..6 quaternion w x y z;
// - world poses are in the file's own frame (BVH files are usually y up; no axis change here).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "marker_take.hpp"  // Provenance

namespace mimic {

struct SkeletonJoint {
    std::string name;
    int parent = -1;                        // index of the parent joint, -1 for the root
    Eigen::Vector3d rest_offset = Eigen::Vector3d::Zero();  // m, in the parent frame (BVH OFFSET)
    Eigen::Quaterniond rest_rotation = Eigen::Quaterniond::Identity();  // identity for BVH
    bool end_site = false;                  // no channels of its own (BVH "End Site", FBX leaf bone)
    std::string channels;                   // BVH channel order as written, e.g. "Zrotation Yrotation Xrotation"
};

// World positions (m) and orientations of every joint at one frame.
struct SkeletonPose {
    std::vector<Eigen::Vector3d> positions;
    std::vector<Eigen::Quaterniond> orientations;
};

class SkeletonTake {
public:
    static constexpr std::size_t kStride = 7;  // tx ty tz qw qx qy qz

    SkeletonTake() = default;
    // Local transforms start at each joint's rest transform. Throws std::invalid_argument when a
    // parent index does not precede its child.
    SkeletonTake(std::vector<SkeletonJoint> joints, double rate_hz, std::size_t frames);

    std::size_t frame_count() const { return frames_; }
    std::size_t joint_count() const { return joints_.size(); }
    double rate_hz() const { return rate_hz_; }
    double duration_s() const { return frames_ > 0 && rate_hz_ > 0 ? double(frames_ - 1) / rate_hz_ : 0.0; }
    const std::vector<SkeletonJoint>& joints() const { return joints_; }
    const SkeletonJoint& joint(std::size_t j) const { return joints_[j]; }

    // Index of a joint by exact name, or -1.
    int find(const std::string& name) const;

    Eigen::Vector3d translation(std::size_t frame, std::size_t joint) const;
    Eigen::Quaterniond rotation(std::size_t frame, std::size_t joint) const;
    void set_local(std::size_t frame, std::size_t joint, const Eigen::Vector3d& t, const Eigen::Quaterniond& q);

    // Raw storage, frame-major (see the file comment).
    const std::vector<double>& local_data() const { return local_; }

    // World pose of `frame` into caller buffers of joint_count() entries each; allocates nothing.
    // Forward kinematics down the tree: p_j = p_parent + R_parent t_j, R_j = R_parent R(q_j).
    void world_pose(std::size_t frame, std::span<Eigen::Vector3d> positions,
                    std::span<Eigen::Quaterniond> orientations) const;
    // Convenience: the same, allocating the result.
    SkeletonPose world_pose(std::size_t frame) const;
    // World pose of the rest (bind) transforms: BVH OFFSETs with all rotations zero.
    SkeletonPose rest_pose() const;

    // Drop frames [0, count) (e.g. the leading T-pose of CMU conversions).
    void drop_leading_frames(std::size_t count);

    Provenance provenance;
    // True when the first frame looks like the calibration T-pose CMU's BVH conversions prepend
    // (see detect_tpose_first_frame). Reported, never dropped silently: see drop_tpose_frame().
    bool tpose_first_frame = false;

private:
    std::vector<SkeletonJoint> joints_;
    double rate_hz_ = 0.0;
    std::size_t frames_ = 0;
    std::vector<double> local_;
};

// Drops the first frame when take.tpose_first_frame is set; clears the flag and records it in
// provenance.warnings. Returns whether a frame was dropped.
bool drop_tpose_frame(SkeletonTake& take);

// The joint tree as indented text lines for `mimic inspect`, two spaces per level, e.g.
//   "Hips  [Xposition Yposition Zposition Zrotation Yrotation Xrotation]"
//   "  LHipJoint  offset 0.0000 0.0000 0.0000 m  [Zrotation Yrotation Xrotation]"
//   "            EndSite_LeftToeBase  offset 0.0000 0.0000 0.0671 m  (end site)"
std::vector<std::string> joint_tree_lines(const SkeletonTake& take);

// Frames [first, first + count) of a take (clipped to its end), same joints, rate and provenance.
SkeletonTake skeleton_frames(const SkeletonTake& take, std::size_t first, std::size_t count);

}  // namespace mimic
