// 6D Jacobians of bodies and frames with respect to v (the world-aligned velocity of
// robot_model.hpp): rows [linear; angular], columns nv.
#pragma once

#include <Eigen/Core>

#include "src/robot/robot_data.hpp"
#include "src/robot/robot_model.hpp"

namespace mimic::robot {

// Fills data.J: column k is the motion produced by a unit velocity of dof k, as [linear; angular]
// in world axes with the linear part taken at the world origin. Assumes forward_kinematics (or
// update_body_placements) has been called for the current q. Allocation-free.
void compute_joint_jacobians(const RobotModel& model, RobotData& data);

// J (6 x nv, any Eigen matrix or block) = Jacobian of frame `frame` in world axes at the frame
// origin: [d(origin)/dt; angular velocity] = J v, both world. Columns outside the frame's support
// are zero. Assumes forward_kinematics then compute_joint_jacobians (throws std::logic_error if
// the joint Jacobians are stale). Allocation-free.
void frame_jacobian(const RobotModel& model, const RobotData& data, int frame, Eigen::Ref<Eigen::MatrixXd> J);

// Same at an arbitrary point rigidly attached to `body`, given in world coordinates.
void body_point_jacobian(const RobotModel& model, const RobotData& data, int body, const Eigen::Vector3d& point_world,
                         Eigen::Ref<Eigen::MatrixXd> J);

}  // namespace mimic::robot
