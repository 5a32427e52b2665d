#include "src/balance/multibody_zmp.hpp"

#include "src/robot/rnea.hpp"

namespace mimic::balance {

bool multibody_zmp(const robot::RobotModel& model, robot::RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& a,
                   Eigen::Vector2d& zmp, double* normal_force) {
    const Eigen::VectorXd& tau = robot::rnea(model, data, q, v, a);
    const Eigen::Vector3d f = tau.head<3>();
    const Eigen::Vector3d m = tau.segment<3>(3);
    const Eigen::Vector3d pb = q.head<3>();
    if (normal_force) *normal_force = f.z();
    if (!(f.z() > 1e-9)) return false;
    const Eigen::Vector2d p(pb.x() - (m.y() + pb.z() * f.x()) / f.z(), pb.y() + (m.x() - pb.z() * f.y()) / f.z());
    if (!p.allFinite()) return false;
    zmp = p;
    return true;
}

}  // namespace mimic::balance
