#include "src/retarget/direction_task.hpp"

#include <cmath>
#include <numbers>

#include "src/robot/frame_jacobian.hpp"

namespace mimic::retarget {

Eigen::Vector3d direction_error(const Eigen::Vector3d& v, const Eigen::Vector3d& t) {
    const Eigen::Vector3d c = v.cross(t);
    const double s = c.norm();
    const double angle = std::atan2(s, v.dot(t));
    if (s > 1e-9) return c * (angle / s);
    if (angle < 1.0) return c;  // aligned: c ~ angle u already
    // Opposite: every axis perpendicular to v turns it onto t; take the vertical's part (turn
    // about z), or x when v itself is vertical.
    Eigen::Vector3d u = Eigen::Vector3d::UnitZ() - v.z() * v;
    if (u.norm() < 1e-6) u = Eigen::Vector3d::UnitX() - v.x() * v;
    return u.normalized() * angle;
}

DirectionTask::DirectionTask(const robot::RobotModel& model, int frame_index, const Eigen::Vector3d& frame_axis,
                             const Eigen::Vector3d& target_vector)
    : Task(3, model.nv), frame(frame_index), axis(frame_axis), target(target_vector) {}

void DirectionTask::compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                                 const Eigen::Ref<const Eigen::VectorXd>&) {
    robot::frame_jacobian(model, data, frame, frame_jacobian_);
    const Eigen::Vector3d v = (data.oMf[std::size_t(frame)].R * axis).normalized();
    full_error_ = direction_error(v, target.normalized());
    const Eigen::Matrix3d project = Eigen::Matrix3d::Identity() - v * v.transpose();
    full_jacobian_.noalias() = project * frame_jacobian_.bottomRows(3);
}

namespace {
constexpr double kMinHorizontal2 = 3e-6;  // |V_xy|^2 below this (0.1 deg from vertical): no heading
}

double heading_error(const Eigen::Vector3d& v, const Eigen::Vector3d& t) {
    if (v.head<2>().squaredNorm() < kMinHorizontal2 * v.squaredNorm() ||
        t.head<2>().squaredNorm() < kMinHorizontal2 * t.squaredNorm())
        return 0.0;
    return std::remainder(std::atan2(t.y(), t.x()) - std::atan2(v.y(), v.x()), 2.0 * std::numbers::pi);
}

HeadingTask::HeadingTask(const robot::RobotModel& model, int frame_index, const Eigen::Vector3d& frame_axis,
                         const Eigen::Vector3d& target_vector)
    : Task(1, model.nv), frame(frame_index), axis(frame_axis), target(target_vector) {}

void HeadingTask::compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                               const Eigen::Ref<const Eigen::VectorXd>&) {
    robot::frame_jacobian(model, data, frame, frame_jacobian_);
    const Eigen::Vector3d v = (data.oMf[std::size_t(frame)].R * axis).normalized();
    const double h2 = v.head<2>().squaredNorm();
    full_error_[0] = heading_error(v, target);
    if (h2 < kMinHorizontal2) {
        full_jacobian_.setZero();
        return;
    }
    const Eigen::RowVector3d d(-v.z() * v.x() / h2, -v.z() * v.y() / h2, 1.0);
    full_jacobian_.row(0).noalias() = d * frame_jacobian_.bottomRows(3);
}

}  // namespace mimic::retarget
