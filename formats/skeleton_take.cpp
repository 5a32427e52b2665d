#include "skeleton_take.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace mimic {

SkeletonTake::SkeletonTake(std::vector<SkeletonJoint> joints, double rate_hz, std::size_t frames)
    : joints_(std::move(joints)), rate_hz_(rate_hz), frames_(frames) {
    for (std::size_t j = 0; j < joints_.size(); ++j) {
        const int p = joints_[j].parent;
        if (p >= int(j) || p < -1 || (p == -1 && j != 0))
            throw std::invalid_argument("SkeletonTake: joint '" + joints_[j].name +
                                        "' must come after its parent and only joint 0 is the root");
    }
    local_.assign(frames_ * joints_.size() * kStride, 0.0);
    for (std::size_t f = 0; f < frames_; ++f)
        for (std::size_t j = 0; j < joints_.size(); ++j)
            set_local(f, j, joints_[j].rest_offset, joints_[j].rest_rotation);
}

int SkeletonTake::find(const std::string& name) const {
    auto it = std::find_if(joints_.begin(), joints_.end(), [&](const SkeletonJoint& j) { return j.name == name; });
    return it == joints_.end() ? -1 : int(it - joints_.begin());
}

Eigen::Vector3d SkeletonTake::translation(std::size_t frame, std::size_t joint) const {
    const double* v = &local_[(frame * joints_.size() + joint) * kStride];
    return {v[0], v[1], v[2]};
}

Eigen::Quaterniond SkeletonTake::rotation(std::size_t frame, std::size_t joint) const {
    const double* v = &local_[(frame * joints_.size() + joint) * kStride];
    return {v[3], v[4], v[5], v[6]};
}

void SkeletonTake::set_local(std::size_t frame, std::size_t joint, const Eigen::Vector3d& t,
                             const Eigen::Quaterniond& q) {
    double* v = &local_[(frame * joints_.size() + joint) * kStride];
    v[0] = t.x(), v[1] = t.y(), v[2] = t.z();
    v[3] = q.w(), v[4] = q.x(), v[5] = q.y(), v[6] = q.z();
}

void SkeletonTake::world_pose(std::size_t frame, std::span<Eigen::Vector3d> positions,
                              std::span<Eigen::Quaterniond> orientations) const {
    if (frame >= frames_ || positions.size() != joints_.size() || orientations.size() != joints_.size())
        throw std::invalid_argument("SkeletonTake::world_pose: frame out of range or buffers of the wrong size");
    const double* v = &local_[frame * joints_.size() * kStride];
    for (std::size_t j = 0; j < joints_.size(); ++j, v += kStride) {
        const Eigen::Vector3d t(v[0], v[1], v[2]);
        const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
        const int p = joints_[j].parent;
        if (p < 0) {
            positions[j] = t;
            orientations[j] = q;
        } else {
            positions[j] = positions[std::size_t(p)] + orientations[std::size_t(p)] * t;
            orientations[j] = orientations[std::size_t(p)] * q;
        }
    }
}

SkeletonPose SkeletonTake::world_pose(std::size_t frame) const {
    SkeletonPose pose;
    pose.positions.resize(joints_.size());
    pose.orientations.resize(joints_.size());
    world_pose(frame, pose.positions, pose.orientations);
    return pose;
}

SkeletonPose SkeletonTake::rest_pose() const {
    SkeletonPose pose;
    pose.positions.resize(joints_.size());
    pose.orientations.resize(joints_.size());
    for (std::size_t j = 0; j < joints_.size(); ++j) {
        const SkeletonJoint& joint = joints_[j];
        if (joint.parent < 0) {
            pose.positions[j] = joint.rest_offset;
            pose.orientations[j] = joint.rest_rotation;
        } else {
            const auto p = std::size_t(joint.parent);
            pose.positions[j] = pose.positions[p] + pose.orientations[p] * joint.rest_offset;
            pose.orientations[j] = pose.orientations[p] * joint.rest_rotation;
        }
    }
    return pose;
}

void SkeletonTake::drop_leading_frames(std::size_t count) {
    count = std::min(count, frames_);
    const std::size_t per_frame = joints_.size() * kStride;
    local_.erase(local_.begin(), local_.begin() + std::ptrdiff_t(count * per_frame));
    frames_ -= count;
}

bool drop_tpose_frame(SkeletonTake& take) {
    if (!take.tpose_first_frame || take.frame_count() == 0) return false;
    take.drop_leading_frames(1);
    take.tpose_first_frame = false;
    take.provenance.warnings.push_back("dropped the leading T-pose frame");
    return true;
}

namespace {

void append_subtree(const SkeletonTake& take, const std::vector<std::vector<std::size_t>>& children,
                    std::size_t j, int depth, std::vector<std::string>& lines) {
    const SkeletonJoint& joint = take.joint(j);
    std::string line(std::size_t(depth) * 2, ' ');
    line += joint.name;
    if (joint.parent >= 0) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "  offset %.4f %.4f %.4f m", joint.rest_offset.x(), joint.rest_offset.y(),
                      joint.rest_offset.z());
        line += buf;
    }
    if (joint.end_site)
        line += "  (end site)";
    else if (!joint.channels.empty())
        line += "  [" + joint.channels + "]";
    lines.push_back(std::move(line));
    for (std::size_t c : children[j]) append_subtree(take, children, c, depth + 1, lines);
}

}  // namespace

std::vector<std::string> joint_tree_lines(const SkeletonTake& take) {
    std::vector<std::vector<std::size_t>> children(take.joint_count());
    for (std::size_t j = 1; j < take.joint_count(); ++j) children[std::size_t(take.joint(j).parent)].push_back(j);
    std::vector<std::string> lines;
    if (take.joint_count() > 0) append_subtree(take, children, 0, 0, lines);
    return lines;
}

SkeletonTake skeleton_frames(const SkeletonTake& take, std::size_t first, std::size_t count) {
    first = std::min(first, take.frame_count());
    count = std::min(count, take.frame_count() - first);
    SkeletonTake out(take.joints(), take.rate_hz(), count);
    out.provenance = take.provenance;
    out.tpose_first_frame = take.tpose_first_frame && first == 0;
    for (std::size_t f = 0; f < count; ++f)
        for (std::size_t j = 0; j < take.joint_count(); ++j)
            out.set_local(f, j, take.translation(first + f, j), take.rotation(first + f, j));
    return out;
}

}  // namespace mimic
