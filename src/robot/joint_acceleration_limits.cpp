#include "src/robot/joint_acceleration_limits.hpp"

#include <limits>

#include <Eigen/Geometry>

namespace mimic::robot {

Eigen::VectorXd joint_acceleration_limits(const RobotModel& model, const RobotData& data,
                                          const std::vector<int>& grounded_bodies) {
    const int nb = int(model.bodies.size());
    const int nj = model.num_joints();
    Eigen::VectorXd limits = Eigen::VectorXd::Constant(nj, std::numeric_limits<double>::infinity());
    std::vector<char> in_subtree(static_cast<std::size_t>(nb), 0);
    for (int j = 0; j < nj; ++j) {
        const Joint& joint = model.joints[std::size_t(j)];
        const int root = joint.body;
        // Bodies are numbered depth first, parents before children (robot_model.hpp): one pass.
        for (int b = 0; b < nb; ++b) {
            const int parent = model.bodies[std::size_t(b)].parent;
            in_subtree[std::size_t(b)] = b == root || (parent >= 0 && in_subtree[std::size_t(parent)]);
        }
        bool holds_a_foot = false;
        for (const int g : grounded_bodies) holds_a_foot |= g >= 0 && g < nb && in_subtree[std::size_t(g)];
        const SE3& at = data.oMi[std::size_t(root)];
        const Eigen::Vector3d axis = at.R * model.bodies[std::size_t(root)].axis;
        double inertia = 0.0;
        for (int b = 0; b < nb; ++b) {
            if (bool(in_subtree[std::size_t(b)]) == holds_a_foot) continue;  // the part that stays put
            const SpatialInertia& body = model.bodies[std::size_t(b)].inertia;
            if (body.mass <= 0.0) continue;
            const SE3& o = data.oMi[std::size_t(b)];
            if (joint.type == "prismatic") {
                inertia += body.mass;
                continue;
            }
            const Eigen::Vector3d lever = axis.cross(o.act(body.com) - at.p);
            inertia += axis.dot(o.R * body.inertia_com * o.R.transpose() * axis) + body.mass * lever.squaredNorm();
        }
        if (joint.effort > 0.0 && inertia > 1e-9) limits[j] = joint.effort / inertia;
    }
    return limits;
}

}  // namespace mimic::robot
