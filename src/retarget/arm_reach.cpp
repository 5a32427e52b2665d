#include "src/retarget/arm_reach.hpp"

#include <algorithm>

#include <Eigen/Cholesky>

#include "src/robot/forward_kinematics.hpp"

namespace mimic::retarget {

void clamped_dls_step(Eigen::Matrix<double, 3, Eigen::Dynamic>& jacobian, const Eigen::Vector3d& e, double damping2,
                      double trust, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, Eigen::VectorXd& qa,
                      Eigen::VectorXd& dq) {
    for (Eigen::Index i = 0; i < qa.size(); ++i) {
        const double pull = jacobian.col(i).dot(e);
        if ((qa[i] <= lo[i] && pull < 0) || (qa[i] >= hi[i] && pull > 0)) jacobian.col(i).setZero();
    }
    const Eigen::Matrix3d a = jacobian * jacobian.transpose() + damping2 * Eigen::Matrix3d::Identity();
    dq.noalias() = jacobian.transpose() * a.ldlt().solve(e);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > trust) dq *= trust / largest;
    qa = (qa + dq).cwiseMax(lo).cwiseMin(hi);
}

ArmReachCheck::ArmReachCheck(const RobotSetup& setup, int wrist_frame, const Eigen::Vector3d& wrist_offset,
                             const ArmReach& reach)
    : setup_(&setup), wrist_frame_(wrist_frame), offset_(wrist_offset) {
    const auto& m = setup.model;
    for (int b = m.frames[std::size_t(wrist_frame)].body; b >= reach.shoulder_body && b > 0; b = m.bodies[std::size_t(b)].parent)
        bodies_.insert(bodies_.begin(), b);
    parent_body_ = bodies_.empty() ? m.frames[std::size_t(wrist_frame)].body : m.bodies[std::size_t(bodies_.front())].parent;
    const int k = int(bodies_.size());
    qa_.resize(k), lo_.resize(k), hi_.resize(k), dq_.resize(k);
    jacobian_.resize(3, k);
    placements_.resize(std::size_t(k));
    for (int i = 0; i < k; ++i) {
        const int j = bodies_[std::size_t(i)] - 1;  // joints[j].body == j + 1
        lo_[i] = setup.q_min[j];
        hi_[i] = setup.q_max[j];
    }
}

// The wrist point at qa_ (world) and, when asked, its Jacobian over the chain's joints.
Eigen::Vector3d ArmReachCheck::wrist_point(Eigen::Matrix<double, 3, Eigen::Dynamic>* jacobian) {
    const auto& m = setup_->model;
    const int k = int(bodies_.size());
    for (int i = 0; i < k; ++i) {
        const robot::SE3& parent = i == 0 ? base_ : placements_[std::size_t(i - 1)];
        placements_[std::size_t(i)] = parent * robot::joint_transform(m.bodies[std::size_t(bodies_[std::size_t(i)])], qa_[i]);
    }
    const robot::SE3& last = k > 0 ? placements_[std::size_t(k - 1)] : base_;
    const Eigen::Vector3d p = (last * m.frames[std::size_t(wrist_frame_)].placement).act(offset_);
    if (jacobian) {
        for (int i = 0; i < k; ++i) {
            const robot::Body& b = m.bodies[std::size_t(bodies_[std::size_t(i)])];
            const robot::SE3& o = placements_[std::size_t(i)];
            const Eigen::Vector3d axis = o.R * b.axis;
            jacobian->col(i) = b.kind == robot::JointKind::Prismatic ? axis : Eigen::Vector3d(axis.cross(p - o.p));
        }
    }
    return p;
}

double ArmReachCheck::residual(const robot::RobotData& data, const Eigen::VectorXd& q, const Eigen::Vector3d& target) {
    base_ = data.oMi[std::size_t(parent_body_)];
    const int k = int(bodies_.size());
    for (int i = 0; i < k; ++i) qa_[i] = q[7 + bodies_[std::size_t(i)] - 1];
    const double damping2 = 1e-4;  // (0.01 m)^2: steps stay finite where the arm is stretched
    double best = (target - wrist_point(nullptr)).norm();
    for (int it = 0; it < max_iterations && best > tolerance_m; ++it) {
        const Eigen::Vector3d e = target - wrist_point(&jacobian_);
        clamped_dls_step(jacobian_, e, damping2, 0.2, lo_, hi_, qa_, dq_);
        const double now = (target - wrist_point(nullptr)).norm();
        if (now > best - 1e-5) {  // no progress: the closest the arm gets from here
            best = std::min(best, now);
            break;
        }
        best = now;
    }
    return best;
}

}  // namespace mimic::retarget
