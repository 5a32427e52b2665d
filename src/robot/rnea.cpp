#include "src/robot/rnea.hpp"

#include "src/robot/configuration.hpp"
#include "src/robot/forward_kinematics.hpp"

namespace mimic::robot {
namespace {

// Motion subspace S of a body's joint in its own frame: [0; axis] revolute, [axis; 0] prismatic.
Vector6d motion_subspace(const Body& body) {
    Vector6d s = Vector6d::Zero();
    if (body.kind == JointKind::Prismatic)
        s.head<3>() = body.axis;
    else
        s.tail<3>() = body.axis;
    return s;
}

// Base twist in the base frame from the world-aligned v[0:6] (linear velocity of the base origin,
// angular velocity).
Vector6d base_velocity(const SE3& oM0, const Eigen::Ref<const Eigen::VectorXd>& v) {
    Vector6d v0;
    v0.head<3>() = oM0.R.transpose() * v.head<3>();
    v0.tail<3>() = oM0.R.transpose() * v.segment<3>(3);
    return v0;
}

// Forward velocity pass: data.v for every body.
void velocities(const RobotModel& model, RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& v) {
    data.v[0] = base_velocity(data.oMi[0], v);
    const int nb = model.num_bodies();
    for (int i = 1; i < nb; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        const Body& body = model.bodies[ui];
        data.v[ui] = motion_to_child(data.liMi[ui], data.v[static_cast<std::size_t>(body.parent)]) +
                     motion_subspace(body) * v[body.iv];
    }
}

}  // namespace

const Eigen::VectorXd& rnea(const RobotModel& model, RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& a) {
    check_v(model, v, "v");
    check_v(model, a, "a");
    update_body_placements(model, data, q);
    velocities(model, data, v);

    // Base acceleration in the base frame. With world-aligned base velocity (v_w, w_w) the body
    // twist is (R^T v_w, R^T w_w); its time derivative is (R^T (a_w - w_w x v_w), R^T alpha_w).
    // Gravity enters as the base acceleration -g (Featherstone sec. 5.3).
    const Eigen::Matrix3d& R0 = data.oMi[0].R;
    const Eigen::Vector3d w = v.segment<3>(3);
    data.a[0].head<3>() = R0.transpose() * (a.head<3>() - w.cross(v.head<3>()) - model.gravity);
    data.a[0].tail<3>() = R0.transpose() * a.segment<3>(3);
    const Body& base = model.bodies[0];
    data.f[0] = base.inertia * data.a[0] + cross_force(data.v[0], base.inertia * data.v[0]);

    const int nb = model.num_bodies();
    for (int i = 1; i < nb; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        const Body& body = model.bodies[ui];
        const Vector6d s = motion_subspace(body);
        // a_i = X a_parent + S qdd + v_i x (S qd)   (Featherstone eq. 5.7, S constant in the body)
        data.a[ui] = motion_to_child(data.liMi[ui], data.a[static_cast<std::size_t>(body.parent)]) + s * a[body.iv] +
                     cross_motion(data.v[ui], s * v[body.iv]);
        // f_i = I a_i + v_i x* I v_i   (eq. 5.9)
        data.f[ui] = body.inertia * data.a[ui] + cross_force(data.v[ui], body.inertia * data.v[ui]);
    }
    // Backward pass: tau_i = S^T f_i, f_parent += X^T f_i   (eq. 5.10-5.11)
    for (int i = nb - 1; i > 0; --i) {
        const auto ui = static_cast<std::size_t>(i);
        const Body& body = model.bodies[ui];
        data.tau[body.iv] = motion_subspace(body).dot(data.f[ui]);
        data.f[static_cast<std::size_t>(body.parent)] += force_to_parent(data.liMi[ui], data.f[ui]);
    }
    // The base wrench, from the base frame to world axes (still about the base origin): dual of v[0:6].
    data.tau.head<3>() = R0 * data.f[0].head<3>();
    data.tau.segment<3>(3) = R0 * data.f[0].tail<3>();
    return data.tau;
}

void momentum(const RobotModel& model, RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
              const Eigen::Ref<const Eigen::VectorXd>& v) {
    check_v(model, v, "v");
    update_body_placements(model, data, q);
    velocities(model, data, v);
    Eigen::Vector3d linear = Eigen::Vector3d::Zero();
    Eigen::Vector3d angular_origin = Eigen::Vector3d::Zero();  // about the world origin
    Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
    const int nb = model.num_bodies();
    for (int i = 0; i < nb; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        const SpatialInertia& in = model.bodies[ui].inertia;
        const SE3& oMi = data.oMi[ui];
        const Vector6d h = in * data.v[ui];  // body frame, about the body origin
        const Eigen::Vector3d h_lin = oMi.R * h.head<3>();
        linear += h_lin;
        angular_origin += oMi.R * h.tail<3>() + oMi.p.cross(h_lin);
        first_moment += in.mass * oMi.act(in.com);
    }
    data.com = model.total_mass > 0.0 ? Eigen::Vector3d(first_moment / model.total_mass) : data.oMi[0].p;
    data.com_valid = false;  // subtree CoMs were not updated
    data.linear_momentum = linear;
    data.angular_momentum = angular_origin - data.com.cross(linear);
}

}  // namespace mimic::robot
