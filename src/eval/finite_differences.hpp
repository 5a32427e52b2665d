// Velocities and accelerations of a sampled robot motion by finite differences, in the velocity
// coordinates of robot_model.hpp (base linear and angular velocity in world axes, joint rates).
//   v_i = (q_{i+1} (-) q_{i-1}) / (2 dt)                          central, second order
//   a_i = ((q_{i+1} (-) q_i) - (q_i (-) q_{i-1})) / dt^2           central, second order
// where b (-) a is the velocity that takes a to b in unit time (base: position difference and the
// rotation vector log(R_b R_a^T); joints: difference). At the first and last frame one-sided
// differences are used for v and the neighbour's a is repeated; a single frame has v = a = 0.
#pragma once

#include <Eigen/Core>

#include "src/robot/robot_model.hpp"

namespace mimic::eval {

// b (-) a in velocity coordinates (nv), the inverse of robot::integrate over unit time.
void configuration_difference(const robot::RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& a,
                              const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> out);

// motion: nq x frames (one configuration per column). Fills v and a (nv x frames).
void differentiate_motion(const robot::RobotModel& model, const Eigen::MatrixXd& motion, double dt,
                          Eigen::MatrixXd& v, Eigen::MatrixXd& a);

}  // namespace mimic::eval
