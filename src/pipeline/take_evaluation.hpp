// The evaluation of a solved take (metrics.json, tracking.csv; docs/retarget.md): the tracking
// RMS of every target against what the robot achieved, the limits, the smoothness, the multi-body
// ZMP against the balance plan's support polygon, the self-collisions, and the IK's effort.
#pragma once

#include <functional>
#include <string>

#include <Eigen/Core>

#include "src/eval/retarget_metrics.hpp"
#include "src/retarget/frame_solver.hpp"
#include "src/retarget/robot_setup.hpp"
#include "src/retarget/solved_take.hpp"

namespace mimic::pipeline {

struct EvaluationOptions {
    // Self-collisions are counted with the setup's checker (RobotSetup::self_collision) unless this
    // is false; `self_collision`, when set, replaces the checker's verdict for configuration q.
    bool check_self_collisions = true;
    std::function<bool(const retarget::RobotSetup& setup, const Eigen::VectorXd& q)> self_collision;
};

// Fills m's tracking, limit, smoothness, ZMP, self-collision and IK figures (the `ik` options say
// what bounded the accelerations), and solved.zmp / zmp_margin.
void evaluate_solved_take(const retarget::RobotSetup& setup, retarget::SolvedTake& solved,
                          const retarget::FrameSolverOptions& ik, const EvaluationOptions& options, eval::RetargetMetrics& m);

// tracking.csv: per frame, the stance, the task errors (m, deg), the solver's iterations, whether
// each wrist target is within reach, and the multi-body ZMP with its margin: the data behind the
// RMS figures, for plots. The ZMP cells are empty on frames whose ZMP is left out (the feet
// unloaded): a number there, even 0, would read as a margin.
void write_tracking_csv(const retarget::RobotSetup& setup, const retarget::SolvedTake& solved, const std::string& path);

}  // namespace mimic::pipeline
