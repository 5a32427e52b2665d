// The acceleration each joint's motor can give the part of the robot it swings: effort / inertia
// about the joint's axis (issue 15 item 2: "joint accelerations stay physical: a default bound
// derived from the robot"). The part it swings is the subtree beyond the joint, or, for a joint
// between the base and a foot that stands on the floor (a leg), everything else: the stance knee
// lifts the whole body, not the shank. The inertia is taken at one posture (the starting one,
// HRP-2's half-sitting) with the bodies' own inertia tensors and the parallel-axis term (Featherstone
// 2008, ch. 2). It ignores gravity and the other joints' torques, so it is an upper bound on what
// the motor could do, not a plan: a motion above it is certainly not playable. A joint whose URDF
// gives no effort, or that swings no mass, gets no bound (infinity).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "src/robot/robot_data.hpp"
#include "src/robot/robot_model.hpp"

namespace mimic::robot {

// Per joint (model.joints order): rad/s^2 (m/s^2 for a prismatic joint). `data` holds the body
// placements of the posture (forward_kinematics done); `grounded_bodies` are the bodies of the
// feet.
Eigen::VectorXd joint_acceleration_limits(const RobotModel& model, const RobotData& data,
                                          const std::vector<int>& grounded_bodies);

}  // namespace mimic::robot
