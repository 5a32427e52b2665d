// Inverse dynamics by the recursive Newton-Euler algorithm with the floating base
// (Featherstone, Rigid Body Dynamics Algorithms, 2008, table 5.1; floating base as in sec. 9.3, with
// gravity folded in as a fictitious base acceleration -g, sec. 5.3), and the whole-body momentum.
#pragma once

#include <Eigen/Core>

#include "src/robot/robot_data.hpp"
#include "src/robot/robot_model.hpp"

namespace mimic::robot {

// tau = M(q) a + C(q, v) v + g(q), of size nv: tau[0:3] the force and tau[3:6] the moment about
// the base origin that must act on the base (world axes; the sum of contact wrenches in free
// flight is zero, so tau[0:6] is what contacts must supply), tau[6:] the joint torques (N m) or
// forces (N). v and a follow the layout of robot_model.hpp (base part world-aligned, a = dv/dt).
// Gravity is model.gravity. Computes the body placements itself (no prior call needed); leaves
// data.v, data.a, data.f in body frames and the result in data.tau. Allocation-free.
const Eigen::VectorXd& rnea(const RobotModel& model, RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& a);

// Whole-body linear momentum (kg m/s) and angular momentum about the CoM (kg m^2/s), world axes,
// into data.linear_momentum / data.angular_momentum; also fills data.v (body velocities) and
// data.com. Computes the body placements itself. Allocation-free.
void momentum(const RobotModel& model, RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
              const Eigen::Ref<const Eigen::VectorXd>& v);

}  // namespace mimic::robot
