// The IK stage of a retargeting: the task stack solved frame by frame over a whole take, the feet,
// the CoM and the stance read from a balance plan (src/balance/balance_plan.hpp), the other
// targets from the HN model (frame_targets.hpp), into a SolvedTake.
//
// Two calls, because the plan starts where the robot is when the motion starts:
//   approach()  the robot's slow approach from its starting posture to the first frame's targets,
//               which the plan's CoM starts from;
//   solve(plan) every frame, from the approached posture.
#pragma once

#include <Eigen/Core>

#include "src/balance/balance_plan.hpp"
#include "src/hn/hn_take.hpp"
#include "src/retarget/frame_solver.hpp"
#include "src/retarget/robot_setup.hpp"
#include "src/retarget/solved_take.hpp"

namespace mimic::retarget {

struct TakeSolverOptions {
    FrameSolverOptions ik;
    // The head target is the HN head plus the constant offset that puts the standing posture's
    // head on the robot's head at its starting posture: the scaled performer's head does not sit
    // where the robot's does in half-sitting, and a head task of that high a priority would
    // otherwise stretch the legs to reach it. Off: the HN head as it is (the thesis's form).
    bool align_head = true;
    // The stack: RobotSetup::stepping_stack for a stepping plan, else RobotSetup::stack.
    bool stepping = false;
};

class TakeSolver {
public:
    // `human` and `setup` must outlive the solver.
    TakeSolver(const hn::HumanTake& human, const RobotSetup& setup, const TakeSolverOptions& options);
    // The approach to the first frame (once, before solve): the robot's feet as they were held and
    // its CoM where the first pose puts it, the start of the balance plan. `feet`, when given, is
    // where the feet go during the approach (a stepping plan's first footprints, which a take
    // that starts mid-walk staggers); else they stay where the starting posture has them.
    balance::RobotFeetStart approach(const balance::PlanFrame* feet = nullptr);
    // Every frame of the take, the plan's frames one for one with the HN frames.
    SolvedTake solve(const balance::BalancePlan& plan);

private:
    const hn::HumanTake* human_;
    const RobotSetup* setup_;
    TakeSolverOptions options_;
    FrameSolver solver_;
    Eigen::VectorXd q_;
    FrameTargets targets_;
    Eigen::Vector3d head_offset_ = Eigen::Vector3d::Zero();
    Eigen::Vector2d approach_shift_ = Eigen::Vector2d::Zero();  // the plan's upper-body shift the approach solved
    HeldCounts held_;
    bool approached_ = false;
};

}  // namespace mimic::retarget
