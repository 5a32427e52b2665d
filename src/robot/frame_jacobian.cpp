#include "src/robot/frame_jacobian.hpp"

#include <stdexcept>

namespace mimic::robot {

void compute_joint_jacobians(const RobotModel& model, RobotData& data) {
    // Base: translations along world axes, rotations about world axes through the base origin p0:
    // a point P moves with w x (P - p0) = (p0 x w) + w x P, so the origin term is p0 x e_k.
    const Eigen::Vector3d& p0 = data.oMi[0].p;
    data.J.leftCols<6>().setZero();
    data.J.block<3, 3>(0, 0).setIdentity();
    data.J.block<3, 3>(3, 3).setIdentity();
    data.J.block<3, 3>(0, 3) = skew(p0);
    const int nb = model.num_bodies();
    for (int i = 1; i < nb; ++i) {
        const Body& body = model.bodies[static_cast<std::size_t>(i)];
        const SE3& oMi = data.oMi[static_cast<std::size_t>(i)];
        auto col = data.J.col(body.iv);
        Eigen::Vector3d axis;
        switch (body.kind) {
            case JointKind::RevoluteX: axis = oMi.R.col(0); break;
            case JointKind::RevoluteY: axis = oMi.R.col(1); break;
            case JointKind::RevoluteZ: axis = oMi.R.col(2); break;
            default: axis = oMi.R * body.axis; break;
        }
        if (body.kind == JointKind::Prismatic) {
            col.head<3>() = axis;
            col.tail<3>().setZero();
        } else {
            // Revolute about the axis through the body origin p: origin term p x a.
            col.head<3>() = oMi.p.cross(axis);
            col.tail<3>() = axis;
        }
    }
    data.jacobians_valid = true;
}

void body_point_jacobian(const RobotModel& model, const RobotData& data, int body, const Eigen::Vector3d& point_world,
                         Eigen::Ref<Eigen::MatrixXd> J) {
    if (!data.jacobians_valid)
        throw std::logic_error("frame_jacobian: call forward_kinematics and compute_joint_jacobians first");
    if (J.rows() != 6 || J.cols() != model.nv) throw std::invalid_argument("frame_jacobian: J must be 6 x nv");
    // Column by column through fixed-size maps: J may be a block of a taller stacked matrix, and
    // Eigen's dynamic-size loops over such a block cost several times more.
    double* out = J.data();
    const Eigen::Index stride = J.outerStride();
    for (int k = 0; k < model.nv; ++k) Eigen::Map<Vector6d>(out + k * stride).setZero();
    // Shift each column from the world origin to the point: v_P = v_O + w x P.
    const auto shift = [&](int k) {
        const Eigen::Map<const Vector6d> src(data.J.data() + 6 * k);
        Eigen::Map<Vector6d> dst(out + k * stride);
        dst.head<3>() = src.head<3>() + src.tail<3>().cross(point_world);
        dst.tail<3>() = src.tail<3>();
    };
    for (int i = body; i > 0; i = model.bodies[static_cast<std::size_t>(i)].parent)
        shift(model.bodies[static_cast<std::size_t>(i)].iv);
    for (int k = 0; k < 6; ++k) shift(k);
}

void frame_jacobian(const RobotModel& model, const RobotData& data, int frame, Eigen::Ref<Eigen::MatrixXd> J) {
    const auto uf = static_cast<std::size_t>(frame);
    body_point_jacobian(model, data, model.frames[uf].body, data.oMf[uf].p, J);
}

}  // namespace mimic::robot
