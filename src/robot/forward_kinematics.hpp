// Forward kinematics: the placement in the world of every body and every frame (URDF link).
#pragma once

#include <Eigen/Core>

#include "src/robot/robot_data.hpp"
#include "src/robot/robot_model.hpp"

namespace mimic::robot {

// Fills data.liMi, data.oMi (bodies) and data.oMf (frames), all world <- local, for configuration
// q (size nq, layout in robot_model.hpp). Invalidates the joint Jacobians and the CoM of data.
// Allocation-free.
void forward_kinematics(const RobotModel& model, RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q);

// Bodies only (liMi, oMi), without the frames: what rnea and momentum need.
void update_body_placements(const RobotModel& model, RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q);

// parent body frame -> body frame at joint position qj (joint placement times joint motion).
SE3 joint_transform(const Body& body, double qj);

}  // namespace mimic::robot
