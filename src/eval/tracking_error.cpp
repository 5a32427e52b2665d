#include "src/eval/tracking_error.hpp"

#include <algorithm>
#include <numbers>

namespace mimic::eval {

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;
}

void PositionRms::add(const Eigen::Vector3d& e) {
    norm.add(e.norm());
    x.add(e.x());
    y.add(e.y());
    z.add(e.z());
}

double direction_yaw(const Eigen::Vector3d& v) { return std::atan2(v.y(), v.x()); }
double direction_pitch(const Eigen::Vector3d& v) { return std::atan2(-v.z(), v.head<2>().norm()); }

void DirectionRms::add(const Eigen::Vector3d& target, const Eigen::Vector3d& robot) {
    const double c = std::clamp(target.normalized().dot(robot.normalized()), -1.0, 1.0);
    angle_deg.add(std::acos(c) * kDeg);
    pitch_deg.add((direction_pitch(target) - direction_pitch(robot)) * kDeg);
    double yaw = direction_yaw(target) - direction_yaw(robot);
    yaw = std::remainder(yaw, 2 * std::numbers::pi);
    yaw_deg.add(yaw * kDeg);
    difference.add((target - robot).norm());
}

double rotation_angle_deg(const Eigen::Matrix3d& target, const Eigen::Matrix3d& robot) {
    const double c = std::clamp(((target * robot.transpose()).trace() - 1.0) / 2.0, -1.0, 1.0);
    return std::acos(c) * kDeg;
}

}  // namespace mimic::eval
