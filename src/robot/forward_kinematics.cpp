#include "src/robot/forward_kinematics.hpp"

#include <cmath>

#include "src/robot/configuration.hpp"

namespace mimic::robot {

SE3 joint_transform(const Body& body, double qj) {
    const SE3& m0 = body.joint_placement;
    SE3 out;
    out.p = m0.p;
    const double c = std::cos(qj);
    const double s = std::sin(qj);
    // R0 * Rot(axis, q): for a coordinate axis only two columns of R0 mix.
    switch (body.kind) {
        case JointKind::RevoluteX:
            out.R.col(0) = m0.R.col(0);
            out.R.col(1) = c * m0.R.col(1) + s * m0.R.col(2);
            out.R.col(2) = c * m0.R.col(2) - s * m0.R.col(1);
            break;
        case JointKind::RevoluteY:
            out.R.col(0) = c * m0.R.col(0) - s * m0.R.col(2);
            out.R.col(1) = m0.R.col(1);
            out.R.col(2) = s * m0.R.col(0) + c * m0.R.col(2);
            break;
        case JointKind::RevoluteZ:
            out.R.col(0) = c * m0.R.col(0) + s * m0.R.col(1);
            out.R.col(1) = c * m0.R.col(1) - s * m0.R.col(0);
            out.R.col(2) = m0.R.col(2);
            break;
        case JointKind::Revolute: {
            // Rodrigues: R = I + s [a]x + (1 - c) [a]x^2.
            const Eigen::Matrix3d k = skew(body.axis);
            out.R = m0.R * (Eigen::Matrix3d::Identity() + s * k + (1.0 - c) * (k * k));
            break;
        }
        case JointKind::Prismatic:
            out.R = m0.R;
            out.p = m0.p + m0.R * (body.axis * qj);
            break;
        case JointKind::Base:
            out.R = m0.R;
            break;
    }
    return out;
}

void update_body_placements(const RobotModel& model, RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
    check_q(model, q);
    data.oMi[0] = base_placement(q);
    data.liMi[0] = data.oMi[0];
    const int nb = model.num_bodies();
    for (int i = 1; i < nb; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        const Body& body = model.bodies[ui];
        data.liMi[ui] = joint_transform(body, q[body.iq]);
        data.oMi[ui] = data.oMi[static_cast<std::size_t>(body.parent)] * data.liMi[ui];
    }
    data.jacobians_valid = false;
    data.com_valid = false;
}

void forward_kinematics(const RobotModel& model, RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
    update_body_placements(model, data, q);
    const std::size_t nf = model.frames.size();
    for (std::size_t k = 0; k < nf; ++k) {
        const Frame& frame = model.frames[k];
        const SE3& oMi = data.oMi[static_cast<std::size_t>(frame.body)];
        data.oMf[k] = frame.at_body ? oMi : oMi * frame.placement;
    }
}

}  // namespace mimic::robot
