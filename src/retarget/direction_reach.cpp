#include "src/retarget/direction_reach.hpp"

#include <algorithm>

#include <Eigen/Geometry>

#include "src/retarget/arm_reach.hpp"
#include "src/retarget/direction_task.hpp"
#include "src/robot/forward_kinematics.hpp"

namespace mimic::retarget {

DirectionReachCheck::DirectionReachCheck(const RobotSetup& setup, int frame, int above_frame, const Eigen::Vector3d& axis)
    : setup_(&setup), frame_(frame), axis_(axis.normalized()) {
    const auto& m = setup.model;
    const int stop = m.frames[std::size_t(above_frame)].body;
    for (int b = m.frames[std::size_t(frame)].body; b > 0 && b != stop; b = m.bodies[std::size_t(b)].parent)
        bodies_.insert(bodies_.begin(), b);
    // A chain that does not pass through the link above (a map whose head hangs elsewhere) is
    // checked from the frame's own body: nothing moves, in range only where already met.
    bool through = false;
    for (int b = m.frames[std::size_t(frame)].body; b > 0; b = m.bodies[std::size_t(b)].parent) through |= b == stop;
    if (!through && stop != 0) bodies_.clear();
    parent_body_ = bodies_.empty() ? m.frames[std::size_t(frame)].body : m.bodies[std::size_t(bodies_.front())].parent;
    const int k = int(bodies_.size());
    qa_.resize(k), lo_.resize(k), hi_.resize(k), dq_.resize(k);
    jacobian_.resize(3, k);
    placements_.resize(std::size_t(k));
    for (int i = 0; i < k; ++i) {
        const int j = bodies_[std::size_t(i)] - 1;  // joints[j].body == j + 1
        lo_[i] = setup.q_min[j];
        hi_[i] = setup.q_max[j];
        if (setup.locked[std::size_t(j)]) lo_[i] = hi_[i] = 0.0;  // set from q in residual()
    }
}

// The link's vector at qa_ (world) and, when asked, the rotation Jacobian's columns over the chain.
Eigen::Vector3d DirectionReachCheck::vector(bool with_jacobian) {
    const auto& m = setup_->model;
    const int k = int(bodies_.size());
    for (int i = 0; i < k; ++i) {
        const robot::SE3& parent = i == 0 ? base_ : placements_[std::size_t(i - 1)];
        placements_[std::size_t(i)] = parent * robot::joint_transform(m.bodies[std::size_t(bodies_[std::size_t(i)])], qa_[i]);
    }
    const robot::SE3& last = k > 0 ? placements_[std::size_t(k - 1)] : base_;
    const Eigen::Vector3d v = ((last * m.frames[std::size_t(frame_)].placement).R * axis_).normalized();
    if (with_jacobian) {
        const Eigen::Matrix3d project = Eigen::Matrix3d::Identity() - v * v.transpose();
        for (int i = 0; i < k; ++i) {
            const robot::Body& b = m.bodies[std::size_t(bodies_[std::size_t(i)])];
            jacobian_.col(i) = b.kind == robot::JointKind::Prismatic ? Eigen::Vector3d::Zero()
                                                                     : Eigen::Vector3d(project * (placements_[std::size_t(i)].R * b.axis));
        }
    }
    return v;
}

double DirectionReachCheck::residual(const robot::RobotData& data, const Eigen::VectorXd& q, const Eigen::Vector3d& target) {
    base_ = data.oMi[std::size_t(parent_body_)];
    const int k = int(bodies_.size());
    for (int i = 0; i < k; ++i) {
        const int j = bodies_[std::size_t(i)] - 1;
        qa_[i] = q[7 + j];
        if (setup_->locked[std::size_t(j)]) lo_[i] = hi_[i] = qa_[i];
    }
    const Eigen::Vector3d t = target.normalized();
    const double damping2 = 1e-4;  // (0.01 rad)^2: finite steps at the chain's singularities
    double best = direction_error(vector(false), t).norm();
    for (int it = 0; it < max_iterations && best > tolerance_rad && k > 0; ++it) {
        clamped_dls_step(jacobian_, direction_error(vector(true), t), damping2, 0.3, lo_, hi_, qa_, dq_);
        const double now = direction_error(vector(false), t).norm();
        if (now > best - 1e-6) {  // no progress: the closest the chain gets from here
            best = std::min(best, now);
            break;
        }
        best = now;
    }
    return best;
}

}  // namespace mimic::retarget
