#include "src/robot/configuration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace mimic::robot {

Eigen::VectorXd neutral_configuration(const RobotModel& model) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(std::max(model.nq, 7));
    q.head<7>() << 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0;  // qw = 1
    for (const Joint& j : model.joints)
        if (j.lower <= j.upper) q(j.iq) = std::clamp(0.0, j.lower, j.upper);
    return q;
}

SE3 base_placement(const Eigen::Ref<const Eigen::VectorXd>& q) {
    SE3 m;
    m.p = q.head<3>();
    const Eigen::Quaterniond quat(q[3], q[4], q[5], q[6]);
    const double n = quat.norm();
    if (n > 0.0 && std::isfinite(n)) m.R = Eigen::Quaterniond(quat.coeffs() / n).toRotationMatrix();
    return m;
}

void integrate(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> q_out) {
    check_q(model, q);
    check_v(model, v, "v");
    if (q_out.size() != model.nq) throw std::invalid_argument("integrate: q_out has the wrong size");
    const Eigen::Quaterniond r(q[3], q[4], q[5], q[6]);
    const Eigen::Vector3d w = v.segment<3>(3);
    const double angle = w.norm();
    const Eigen::Quaterniond dr =
        angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle)) : Eigen::Quaterniond::Identity();
    const Eigen::Quaterniond out = (dr * r).normalized();
    q_out.head<3>() = q.head<3>() + v.head<3>();
    q_out[3] = out.w();
    q_out[4] = out.x();
    q_out[5] = out.y();
    q_out[6] = out.z();
    const Eigen::Index nj = model.nv - 6;
    q_out.tail(nj) = q.tail(nj) + v.tail(nj);
}

void check_q(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q) {
    if (q.size() != model.nq)
        throw std::invalid_argument(model.source + ": q has " + std::to_string(q.size()) + " entries, expected nq = " +
                                    std::to_string(model.nq));
}

void check_v(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& v, const char* what) {
    if (v.size() != model.nv)
        throw std::invalid_argument(model.source + ": " + what + " has " + std::to_string(v.size()) +
                                    " entries, expected nv = " + std::to_string(model.nv));
}

}  // namespace mimic::robot
