// Centre of mass of the whole robot and its Jacobian.
#pragma once

#include <Eigen/Core>

#include "src/robot/robot_data.hpp"
#include "src/robot/robot_model.hpp"

namespace mimic::robot {

// Fills data.com (whole-body CoM, world) and data.subtree_com (per body: CoM of the body and its
// descendants, world) and returns data.com. Assumes forward_kinematics (or update_body_placements)
// for the current q. Allocation-free.
const Eigen::Vector3d& center_of_mass(const RobotModel& model, RobotData& data);

// Jcom (3 x nv): d(com)/dt = Jcom v, world. Column of a revolute joint with world axis a through p:
// (m_subtree / m) a x (c_subtree - p) (the subtree rotates rigidly about the axis); prismatic:
// (m_subtree / m) a. Assumes center_of_mass and compute_joint_jacobians. Allocation-free.
void com_jacobian(const RobotModel& model, const RobotData& data, Eigen::Ref<Eigen::MatrixXd> Jcom);

}  // namespace mimic::robot
