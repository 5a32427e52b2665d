// The multi-body ZMP of a motion (Sardain & Bessonnet 2004, "Forces acting on a biped robot.
// Center of pressure - zero moment point", eq. 13; Kajita et al., "Introduction to Humanoid
// Robotics", 2014, sec. 3.3): the inverse dynamics with a free base (robot::rnea) gives the wrench
// (f, m_b) the ground must supply, m_b about the base origin p_b; the ZMP is the point p of the
// floor z = 0 where the wrench's horizontal moment vanishes, m_b + (p_b - p) x f = 0 in x and y:
//   p_x = p_bx - (m_by + p_bz f_x) / f_z,   p_y = p_by + (m_bx - p_bz f_y) / f_z.
// Undefined when f_z <= 0 (the robot is not pushed onto the floor: flight or a pull): the result is
// false and p is left unchanged. `normal_force`, when given, receives f_z (N) in every case, so a
// caller can also refuse a ZMP whose f_z is a sliver of the weight (the division puts it metres or
// kilometres away, which says the feet would unload, not where the pressure centre is).
#pragma once

#include <Eigen/Core>

#include "src/robot/robot_data.hpp"
#include "src/robot/robot_model.hpp"

namespace mimic::balance {

bool multibody_zmp(const robot::RobotModel& model, robot::RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& a,
                   Eigen::Vector2d& zmp, double* normal_force = nullptr);

}  // namespace mimic::balance
