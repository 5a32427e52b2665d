// Is a chest or head direction target within the robot's joint ranges? (docs/retarget.md,
// evaluation: the trunk's "in range" frames.) The counterpart of ArmReachCheck for the
// orientation levels: the joints between the link above in the trunk (the chest's: the waist
// link; the head's: the chest link) and the link itself, alone, with the rest of the robot where
// the frame's solution put it, try to turn the link's vector onto the target, joints clamped into
// their ranges. HRP-2's neck turns the head +-45 deg about the chest and pitches it -30..+45 deg:
// a boxer who keeps his eyes on the opponent while the trunk turns 80 deg (cmu_02_05) asks for
// more, and no stack can give it. Damped least squares on the direction error (rows
// (I - v v^T) J_ang, DirectionTask's), a joint held on a bound dropped from the next step. A link
// with no joint of its own between it and the link above (G1's head on its torso) is in range only
// where the solution already meets the target. No allocation after construction.
#pragma once

#include <numbers>
#include <vector>

#include <Eigen/Core>

#include "src/retarget/robot_setup.hpp"
#include "src/robot/robot_data.hpp"

namespace mimic::retarget {

class DirectionReachCheck {
public:
    // The chain of `frame` (RobotSetup::chest_frame or head_frame) up to the body of `above_frame`
    // (the waist or the chest frame), `axis` the map's forward axis in the frame.
    DirectionReachCheck(const RobotSetup& setup, int frame, int above_frame, const Eigen::Vector3d& axis);
    // Angle (rad) the chain alone leaves between the link's vector and the target, joints in
    // range, the rest of the robot at q; `data` holds the placements of q.
    double residual(const robot::RobotData& data, const Eigen::VectorXd& q, const Eigen::Vector3d& target);

    double tolerance_rad = 0.5 * std::numbers::pi / 180.0;  // in range: within half a degree
    int max_iterations = 30;

private:
    const RobotSetup* setup_;
    int frame_;
    Eigen::Vector3d axis_;
    int parent_body_;
    robot::SE3 base_;
    std::vector<int> bodies_;  // the chain's bodies, the one nearest the root first
    Eigen::VectorXd qa_, lo_, hi_, dq_;
    Eigen::Matrix<double, 3, Eigen::Dynamic> jacobian_;
    std::vector<robot::SE3> placements_;
    Eigen::Vector3d vector(bool with_jacobian);
};

}  // namespace mimic::retarget
