// Retargeting one take (thesis chapter 4; docs/retarget.md), the pipeline in its stages:
//   read      the marker file (formats/capture_file.hpp)
//   human     cleaned, calibrated, scaled markers and the HN model per frame (src/hn/hn_take.hpp)
//   plan      the whole-take balance plan: support, feet, ZMP and CoM references
//             (src/balance/balance_plan.hpp; feet fixed for now)
//   IK        the task stack solved frame by frame into a solved take (src/retarget/take_solver.hpp)
//   metrics   the evaluation of the solved take (take_evaluation.hpp)
//   write     motion.csv, motion.json, targets.csv, tracking.csv, metrics.json, report.md
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/balance/balance_plan.hpp"
#include "src/eval/retarget_metrics.hpp"
#include "src/hn/hn_take.hpp"
#include "src/retarget/frame_solver.hpp"
#include "src/retarget/robot_setup.hpp"
#include "src/retarget/solved_take.hpp"

namespace mimic::pipeline {

// How the robot keeps its balance: feet fixed (thesis chapter 4), stepping (chapter 5), or
// automatic: stepping when the performer's stances show a step or a foot travels (choose_mode).
enum class BalanceMode { automatic, feet_fixed, stepping };
const char* balance_mode_name(BalanceMode mode);  // "auto", "feet-fixed", "stepping"
// "auto", "feet-fixed" or "stepping"; FormatError naming the value otherwise.
BalanceMode parse_balance_mode(const std::string& text);

struct RetargetOptions {
    BalanceMode mode = BalanceMode::automatic;
    hn::HumanOptions human;  // calibration.target_height_m 0: the robot map's height
    balance::StanceOptions stance;
    balance::ComAnticipationOptions com;  // alpha, beta (thesis eq. 4.15)
    balance::SteppingOptions stepping;    // stances, swing, ZMP reference, preview (docs/stepping.md)
    retarget::FrameSolverOptions ik;                // iteration cap, tolerance, damping
    // The head target is the HN head plus the constant offset that puts the standing posture's
    // head on the robot's head at its starting posture: the scaled performer's head does not sit
    // where the robot's does in half-sitting, and a head task of that high a priority would
    // otherwise stretch the legs to reach it. Off: the HN head as it is (the thesis's form).
    bool align_head = true;
    // Self-collisions are counted with the setup's checker (RobotSetup::self_collision) unless this
    // is false; `self_collision`, when set, replaces the checker's verdict for configuration q.
    bool check_self_collisions = true;
    std::function<bool(const retarget::RobotSetup& setup, const Eigen::VectorXd& q)> self_collision;
    // Also write report.md (the rest is always written).
    bool write_report = true;
};

struct RetargetSummary {
    int frames = 0;
    double rate_hz = 0.0;
    double duration_s = 0.0;
    eval::RetargetMetrics metrics;  // everything in metrics.json
    std::vector<std::string> notes;
};

// The mode a take runs in, and why (the report's and the summary's line): `mode` as given, or for
// automatic the one the take's stances call for.
struct ModeChoice {
    BalanceMode mode = BalanceMode::feet_fixed;
    std::string why;
};
ModeChoice choose_mode(const hn::HumanTake& human, const RetargetOptions& options);

// A take retargeted in memory, every stage's result (retarget_take writes them): the human side,
// the solved take (with its plan and ZMP) and the metrics.
struct RetargetRun {
    hn::HumanTake human;
    retarget::SolvedTake solved;
    eval::RetargetMetrics metrics;
    ModeChoice mode;
    balance::SteppingPlan stepping;  // the stepping plan (stances, footprints) when mode is stepping
};

// read -> human -> plan -> IK -> metrics, nothing written. Throws as retarget_take.
RetargetRun run_retarget(const std::string& input, const retarget::RobotSetup& setup, const RetargetOptions& options);

// One take: `input` a C3D or TRC file; every output (motion.csv, motion.json, targets.csv,
// metrics.json, report.md) written into out_dir, which must exist (stage it with
// formats/staged_directory.hpp and commit after). Thread-safe for a shared const setup.
// Throws FormatError("INPUT: what is missing") when the take cannot be transferred (no arm
// markers, lying down, too few frames).
RetargetSummary retarget_take(const std::string& input, const retarget::RobotSetup& setup, const RetargetOptions& options,
                              const std::filesystem::path& out_dir);

}  // namespace mimic::pipeline
