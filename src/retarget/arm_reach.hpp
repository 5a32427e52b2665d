// Can the arm alone put the wrist on its target? (docs/retarget.md, evaluation: the wrists'
// "reachable" frames of table 4.1's comparison.) The arm's length says too little: HRP-2's and
// G1's shoulders do not turn the upper arm behind the back or far across the chest, and an
// elbow bends one way, so a target within the length can still be out of reach.
//
// The check is a small position-only inverse kinematics of the arm chain (shoulder to wrist; the
// body above the shoulder stays where the frame's solution put it), joints inside their ranges:
// damped least squares (Nakamura & Hanafusa 1986) on 3 rows, the joints clamped into their range
// after each step and a joint held at a bound dropped from the next step (Baerlocher & Boulic
// 2004's clamping, REFERENCE section 3), started from the solved posture. Its forward kinematics
// runs over the chain only (a few joints), not the whole robot. No allocation after construction.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "src/retarget/robot_setup.hpp"
#include "src/robot/robot_data.hpp"

namespace mimic::retarget {

// One step of the chain checks (ArmReachCheck, DirectionReachCheck): a joint on a bound that the
// error e pulls further out is dropped (its column zeroed), then dq = J^T (J J^T + damping2 I)^-1 e,
// scaled so that no joint moves more than `trust` rad (the linearisation holds), and qa + dq
// clamped into [lo, hi].
void clamped_dls_step(Eigen::Matrix<double, 3, Eigen::Dynamic>& jacobian, const Eigen::Vector3d& e, double damping2,
                      double trust, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, Eigen::VectorXd& qa,
                      Eigen::VectorXd& dq);

class ArmReachCheck {
public:
    // The arm of `wrist_frame` (RobotSetup::left_wrist_frame or right_wrist_frame) with the map's
    // wrist offset.
    ArmReachCheck(const RobotSetup& setup, int wrist_frame, const Eigen::Vector3d& wrist_offset, const ArmReach& reach);
    // Distance (m) the arm alone leaves between wrist point and target, joints in range, the rest
    // of the robot at q; `data` holds the placements of q (forward kinematics done).
    double residual(const robot::RobotData& data, const Eigen::VectorXd& q, const Eigen::Vector3d& target);

    double tolerance_m = 2e-3;  // reachable: the arm alone gets within this
    int max_iterations = 40;

private:
    const RobotSetup* setup_;
    int wrist_frame_;
    Eigen::Vector3d offset_;
    int parent_body_;             // the body the arm hangs from (kept where the solution put it)
    robot::SE3 base_;             // its placement in the frame being checked
    std::vector<int> bodies_;     // the chain, shoulder first
    Eigen::VectorXd qa_, lo_, hi_, dq_;
    Eigen::Matrix<double, 3, Eigen::Dynamic> jacobian_;
    std::vector<robot::SE3> placements_;
    Eigen::Vector3d wrist_point(Eigen::Matrix<double, 3, Eigen::Dynamic>* jacobian);
};

}  // namespace mimic::retarget
