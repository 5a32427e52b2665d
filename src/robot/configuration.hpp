// Configuration-space helpers for the floating-base layout of robot_model.hpp:
// q = [x y z, qw qx qy qz, joints...], v = [world linear, world angular, joint rates...].
#pragma once

#include <Eigen/Core>

#include "src/robot/robot_model.hpp"

namespace mimic::robot {

// Base at the world origin, identity orientation, every joint at 0 (clamped into its limits).
Eigen::VectorXd neutral_configuration(const RobotModel& model);

// q_out = q (+) v: base position += v[0:3], base rotation = exp([v[3:6]]x) * R (world-frame
// rotation vector), joints += v[6:]. q_out may alias q. Allocation-free.
void integrate(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> q_out);

// World <- base transform of q (quaternion normalized; a zero quaternion reads as identity).
SE3 base_placement(const Eigen::Ref<const Eigen::VectorXd>& q);

// Throws std::invalid_argument unless q.size() == model.nq (resp. v and nv).
void check_q(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q);
void check_v(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& v, const char* what);

}  // namespace mimic::robot
