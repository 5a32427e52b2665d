// The targets of one frame of the stack (thesis 4.3): the scaled HN model in the floor frame
// mapped onto the robot map's links. Targets are what the IK tracks and what the RMS is measured
// against.
//
// An HN element that is invalid at a frame (a lost marker) keeps the previous frame's target, so
// nothing non-finite reaches the solver; a take's first frames fall back to the robot's features
// at its starting posture. `held` counts, per target, the frames that were held.
#pragma once

#include <array>

#include <Eigen/Core>

#include "src/balance/stance_detection.hpp"
#include "src/hn/hn_frame.hpp"
#include "src/retarget/robot_setup.hpp"
#include "src/robot/robot_data.hpp"
#include "src/robot/spatial.hpp"

namespace mimic::retarget {

struct FrameTargets {
    // The foot links' world poses: the balance plan's (src/balance/balance_plan.hpp), held by the
    // stack's foot tasks.
    robot::SE3 left_foot, right_foot;
    // Whether each foot is in contact (the plan's): a swinging foot's task yields to the stance
    // foot's on their shared level (FrameSolverOptions::swing_foot_weight).
    bool left_contact = true, right_contact = true;
    Eigen::Vector2d com = Eigen::Vector2d::Zero();
    Eigen::Vector3d head_position = Eigen::Vector3d::Zero();
    robot::SE3 left_wrist, right_wrist;  // pose of the wrist point: position and link rotation
    Eigen::Vector3d chest = Eigen::Vector3d::UnitX(), waist = Eigen::Vector3d::UnitX(), head = Eigen::Vector3d::UnitX();
    balance::Stance stance = balance::Stance::double_support;
};

// The robot's own features at the placements in `data` (forward_kinematics done; center_of_mass
// done for `com`), in the same form as the targets: what the RMS compares with.
FrameTargets robot_features(const RobotSetup& setup, const robot::RobotData& data);

// The chest, waist or head error (deg) as the metrics measure it: a heading task's horizontal
// directions, else the vectors (eval::direction_parts).
double direction_error_deg(const RobotSetup& setup, TargetKind kind, const Eigen::Vector3d& target,
                           const Eigen::Vector3d& robot);

// Wrist target rotation of eq. 4.14, R_capture = [N x V, N, V], turned into the link's rotation
// with the map's axes (R_link a_n = N, R_link a_f = V). N is made perpendicular to V first.
// False (and r unchanged) when N and V are (nearly) parallel or not finite.
bool wrist_rotation(const Eigen::Vector3d& arm_normal, const Eigen::Vector3d& forearm, const robot::WristElement& map,
                    Eigen::Matrix3d& r);

// Per target (head position, left wrist, right wrist, chest, waist, head orientation): frames held.
struct HeldCounts {
    int head_position = 0, left_wrist = 0, right_wrist = 0, chest = 0, waist = 0, head = 0;
};

// Updates every target whose HN elements are valid in `hn` (the feet, the CoM and the stance are
// set by the caller from the balance plan); `head_offset` is added to the head position (see TakeSolverOptions::align_head).
void update_targets(const hn::HnFrame& hn, const RobotSetup& setup, const Eigen::Vector3d& head_offset,
                    FrameTargets& targets, HeldCounts& held);

}  // namespace mimic::retarget
