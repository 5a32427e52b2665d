// A solved take: what the IK made of a whole take, per frame, for every stage after it (the
// metrics, the report, the later dynamics refinement and the exports) to read. The IK fills the
// motion, the targets it tracked, what the robot achieved, the balance plan it followed and its own
// effort; the evaluation adds the multi-body ZMP (src/pipeline/take_evaluation.hpp).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "src/balance/balance_plan.hpp"
#include "src/retarget/frame_targets.hpp"

namespace mimic::retarget {

// The IK's effort over the take (metrics.json "ik").
struct SolveCounts {
    double iterations_mean = 0.0;
    int iterations_max = 0, frames_at_iteration_cap = 0, frames_not_converged = 0;
    // Frames whose solution was not finite and was replaced by the previous posture (should be 0).
    int non_finite_frames = 0;
    HeldCounts held;  // per target, frames held because its HN elements were invalid
};

struct SolvedTake {
    double rate_hz = 0.0;
    Eigen::MatrixXd q;                  // nq x frames, the robot's order (base position, quaternion w x y z, joints)
    balance::BalancePlan plan;          // what the feet and the CoM followed
    std::vector<FrameTargets> targets;  // what the IK tracked
    std::vector<FrameTargets> achieved; // the robot's features at q
    // Per frame: the arm alone reaches the wrist target (ArmReachCheck); the target is further
    // than the arm's length; the chest's and head's own joints reach their targets
    // (DirectionReachCheck).
    std::vector<char> left_reachable, right_reachable;
    std::vector<char> left_beyond_length, right_beyond_length;
    std::vector<char> chest_in_range, head_in_range;
    std::vector<double> ik_us;   // the frame's solve time
    std::vector<int> iterations;
    SolveCounts counts;

    // Filled by the evaluation: the multi-body ZMP per frame ((0, 0) where it is left out, never
    // read) and its signed distance to the plan's support polygon, NaN where the ZMP is left out
    // (the feet unloaded), so that no file shows a margin for it.
    std::vector<Eigen::Vector2d> zmp;
    std::vector<double> zmp_margin;

    int frames() const { return int(q.cols()); }
};

}  // namespace mimic::retarget
