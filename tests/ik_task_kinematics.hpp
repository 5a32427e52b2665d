// What the ik tasks assume of the robot data (src/ik/tasks.hpp): the kinematics, the joint
// Jacobians and the centre of mass at q. Shared by the ik tests that evaluate tasks directly.
#pragma once

#include <Eigen/Core>

#include "src/robot/center_of_mass.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/frame_jacobian.hpp"
#include "src/robot/robot_data.hpp"
#include "src/robot/robot_model.hpp"

namespace mimic::test {

inline void update_task_kinematics(const robot::RobotModel& model, robot::RobotData& data, const Eigen::VectorXd& q) {
    robot::forward_kinematics(model, data, q);
    robot::compute_joint_jacobians(model, data);
    robot::center_of_mass(model, data);
}

}  // namespace mimic::test
