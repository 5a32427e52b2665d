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

namespace {
Eigen::Vector3d horizontal(const Eigen::Vector3d& v) {
    const Eigen::Vector3d h(v.x(), v.y(), 0.0);
    return h.norm() > 1e-9 ? Eigen::Vector3d(h.normalized()) : Eigen::Vector3d(Eigen::Vector3d::UnitX());
}
}  // namespace

DirectionParts direction_parts(const Eigen::Vector3d& target, const Eigen::Vector3d& robot, bool heading) {
    DirectionParts p;
    if (heading) {
        p.yaw = std::remainder(direction_yaw(target) - direction_yaw(robot), 2 * std::numbers::pi);
        p.angle = std::abs(p.yaw);
        return p;
    }
    const Eigen::Vector3d v = robot.normalized(), t = target.normalized();
    const Eigen::Vector3d c = v.cross(t);
    const double s = c.norm();
    p.angle = std::atan2(s, v.dot(t));
    Eigen::Vector3d a = Eigen::Vector3d::UnitZ() - v.z() * v;  // the vertical, perpendicular to v
    if (a.norm() < 1e-9) a = Eigen::Vector3d::UnitX() - v.x() * v;
    a.normalize();
    // u: the turn's axis; opposite vectors (s = 0, angle pi) turn about the vertical.
    const Eigen::Vector3d u = s > 1e-12 ? Eigen::Vector3d(c / s) : a;
    p.yaw = p.angle * u.dot(a);
    p.pitch = p.angle * u.dot(a.cross(v));
    return p;
}

void DirectionRms::add(const Eigen::Vector3d& target, const Eigen::Vector3d& robot, bool heading) {
    const DirectionParts p = direction_parts(target, robot, heading);
    angle_deg.add(p.angle * kDeg);
    pitch_deg.add(p.pitch * kDeg);
    yaw_deg.add(p.yaw * kDeg);
    difference.add(heading ? (horizontal(target) - horizontal(robot)).norm() : (target - robot).norm());
}

double rotation_angle_deg(const Eigen::Matrix3d& target, const Eigen::Matrix3d& robot) {
    const double c = std::clamp(((target * robot.transpose()).trace() - 1.0) / 2.0, -1.0, 1.0);
    return std::acos(c) * kDeg;
}

}  // namespace mimic::eval
