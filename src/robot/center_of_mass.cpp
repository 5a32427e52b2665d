#include "src/robot/center_of_mass.hpp"

#include <stdexcept>

namespace mimic::robot {

const Eigen::Vector3d& center_of_mass(const RobotModel& model, RobotData& data) {
    const int nb = model.num_bodies();
    // First moments m c (world), accumulated leaves to root; parent[i] < i.
    for (int i = 0; i < nb; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        const SpatialInertia& in = model.bodies[ui].inertia;
        data.subtree_com[ui] = in.mass * data.oMi[ui].act(in.com);
    }
    for (int i = nb - 1; i > 0; --i) {
        const auto ui = static_cast<std::size_t>(i);
        data.subtree_com[static_cast<std::size_t>(model.bodies[ui].parent)] += data.subtree_com[ui];
    }
    for (int i = 0; i < nb; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        const double m = model.subtree_mass[ui];
        // A massless subtree has no CoM: use the body origin (its columns are zero anyway).
        data.subtree_com[ui] = m > 0.0 ? Eigen::Vector3d(data.subtree_com[ui] / m) : data.oMi[ui].p;
    }
    data.com = data.subtree_com[0];
    data.com_valid = true;
    return data.com;
}

void com_jacobian(const RobotModel& model, const RobotData& data, Eigen::Ref<Eigen::MatrixXd> Jcom) {
    if (!data.com_valid || !data.jacobians_valid)
        throw std::logic_error("com_jacobian: call forward_kinematics, compute_joint_jacobians, center_of_mass first");
    if (Jcom.rows() != 3 || Jcom.cols() != model.nv) throw std::invalid_argument("com_jacobian: Jcom must be 3 x nv");
    const double inv_mass = model.total_mass > 0.0 ? 1.0 / model.total_mass : 0.0;
    double* out = Jcom.data();
    const Eigen::Index stride = Jcom.outerStride();
    // Column k of data.J is at the world origin: the subtree CoM moves with lin + ang x c.
    const auto column = [&](int k, std::size_t body) {
        const Eigen::Map<const Vector6d> src(data.J.data() + 6 * k);
        Eigen::Map<Eigen::Vector3d>(out + k * stride) =
            (model.subtree_mass[body] * inv_mass) * (src.head<3>() + src.tail<3>().cross(data.subtree_com[body]));
    };
    for (int k = 0; k < 6; ++k) column(k, 0);
    const int nb = model.num_bodies();
    for (int i = 1; i < nb; ++i) column(model.bodies[static_cast<std::size_t>(i)].iv, static_cast<std::size_t>(i));
}

}  // namespace mimic::robot
