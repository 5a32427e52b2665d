#include "src/pipeline/retarget_take.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "formats/atomic_file.hpp"
#include "formats/capture_file.hpp"
#include "formats/format_error.hpp"
#include "formats/motion_csv.hpp"
#include "formats/motion_json.hpp"
#include "src/core/version.hpp"
#include "src/eval/feet_fixed_check.hpp"
#include "src/pipeline/take_evaluation.hpp"
#include "src/report/retarget_report.hpp"
#include "src/retarget/take_solver.hpp"
#include "src/retarget/targets_csv.hpp"
#include "src/robot/center_of_mass.hpp"
#include "src/robot/forward_kinematics.hpp"

namespace mimic::pipeline {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A take the stack cannot follow: an HN element that a task needs is never seen.
void check_transferable(const hn::HumanTake& human, const std::string& input) {
    if (human.hn.size() < 2) throw FormatError(input, "fewer than 2 frames: nothing to retarget");
    struct Need {
        hn::HnElement element;
        const char* what;
    };
    const Need needs[] = {
        {hn::HnElement::head_position, "the head (head markers)"},
        {hn::HnElement::left_hand, "the left wrist (left hand/wrist markers)"},
        {hn::HnElement::right_hand, "the right wrist (right hand/wrist markers)"},
        {hn::HnElement::left_arm_normal, "the left arm plane (left shoulder, elbow and wrist markers)"},
        {hn::HnElement::right_arm_normal, "the right arm plane (right shoulder, elbow and wrist markers)"},
        {hn::HnElement::chest_normal, "the chest (chest and back markers)"},
        {hn::HnElement::waist_forward, "the waist (pelvis markers)"},
    };
    std::string missing;
    for (const Need& n : needs) {
        const bool seen = std::any_of(human.hn.begin(), human.hn.end(), [&](const hn::HnFrame& f) { return f.is_valid(n.element); });
        if (!seen) missing += (missing.empty() ? "" : ", ") + std::string(n.what);
    }
    if (!missing.empty()) throw FormatError(input, "cannot retarget: no frame has " + missing);
}

RobotMotion to_motion(const retarget::RobotSetup& s, const Eigen::MatrixXd& q, double rate_hz) {
    RobotMotion motion;
    motion.robot = s.model.name;
    motion.rate_hz = rate_hz;
    for (const auto& j : s.model.joints) motion.joint_names.push_back(j.name);
    motion.q = q;
    for (Eigen::Index i = 0; i < q.cols(); ++i) motion.times.push_back(double(i) / rate_hz);
    return motion;
}

nlohmann::json provenance(const std::string& input, const retarget::RobotSetup& s, const RetargetOptions& o, const hn::HumanTake& human,
                          const std::string& mode) {
    return {{"input", input},
            {"mode", mode},
            {"mimic_version", version()},
            {"robot", s.robot},
            {"urdf", s.urdf},
            {"map", s.map_origin},
            {"stack", s.stack.file},
            {"marker_set", human.marker_set.profile.name},
            {"scale", human.calibration.scale},
            {"options",
             {{"com_alpha", o.com.alpha},
              {"com_beta_s", o.com.beta},
              {"com_max_speed_mps", o.com.max_speed_mps},
              {"stance_lift_height_m", o.stance.lift_height_m},
              {"stance_lift_speed_mps", o.stance.lift_speed_mps},
              {"stance_land_height_m", o.stance.land_height_m},
              {"stance_land_speed_mps", o.stance.land_speed_mps},
              {"ik_max_iterations", o.ik.max_iterations},
              {"ik_tolerance", o.ik.tolerance},
              {"ik_max_acceleration", o.ik.max_acceleration},
              {"ik_robot_acceleration_bound", o.ik.robot_acceleration_bound},
              {"ik_avoid_self_collision", o.ik.avoid_self_collision},
              {"align_head", o.align_head}}}};
}

// The robot map's step limits as the footprint planner reads them (a map without them: the
// planner's HRP-2 defaults); backward steps half the forward ones, the yaw between the feet 30 deg
// (balance/footprints.hpp).
balance::FootstepLimits footstep_limits(const robot::StepLimits& map) {
    balance::FootstepLimits limits;
    if (map.max_length > 0) limits.max_forward_m = map.max_length, limits.max_backward_m = 0.5 * map.max_length;
    if (map.min_width > 0) limits.min_width_m = map.min_width;
    if (map.max_width > 0) limits.max_width_m = map.max_width;
    return limits;
}

}  // namespace

const char* balance_mode_name(BalanceMode mode) {
    switch (mode) {
        case BalanceMode::automatic: return "auto";
        case BalanceMode::feet_fixed: return "feet-fixed";
        case BalanceMode::stepping: return "stepping";
    }
    return "auto";
}

BalanceMode parse_balance_mode(const std::string& text) {
    for (const BalanceMode m : {BalanceMode::automatic, BalanceMode::feet_fixed, BalanceMode::stepping})
        if (text == balance_mode_name(m)) return m;
    throw FormatError("--mode", "'" + text + "' is not a mode (auto, feet-fixed or stepping)");
}

ModeChoice choose_mode(const hn::HumanTake& human, const RetargetOptions& options) {
    if (options.mode == BalanceMode::feet_fixed) return {BalanceMode::feet_fixed, "feet-fixed, as asked (--mode feet-fixed)"};
    if (options.mode == BalanceMode::stepping) return {BalanceMode::stepping, "stepping, as asked (--mode stepping)"};
    // Automatic: a step in the performer's stances (a foot that lifts and lands again), or a foot
    // that travels further than the feet-fixed check allows (a slide or a shuffle).
    const double rate = human.markers.rate_hz();
    const balance::StancePhases phases =
        balance::detect_stance_phases(balance::foot_samples_from_hn(human.hn, balance::Foot::left),
                                      balance::foot_samples_from_hn(human.hn, balance::Foot::right), rate,
                                      options.stepping.stances);
    const std::size_t steps = (phases.left.empty() ? 0 : phases.left.size() - 1) + (phases.right.empty() ? 0 : phases.right.size() - 1);
    const eval::FeetFixedCheck travel = eval::check_feet_fixed(human.hn, human.calibration.scale, rate, 0);
    char line[200];
    if (steps > 0) {
        std::snprintf(line, sizeof line, "stepping (auto): the performer steps %zu times", steps);
        return {BalanceMode::stepping, line};
    }
    if (travel.feet_travel) {
        std::snprintf(line, sizeof line, "stepping (auto): the performer's feet travel %.2f m (left) and %.2f m (right)",
                      travel.left_foot_travel_m, travel.right_foot_travel_m);
        return {BalanceMode::stepping, line};
    }
    return {BalanceMode::feet_fixed, "feet-fixed (auto): the performer's feet stay down"};
}

RetargetRun run_retarget(const std::string& input, const retarget::RobotSetup& setup, const RetargetOptions& options) {
    const auto t_start = Clock::now();
    RetargetRun run;
    hn::HumanOptions human_options = options.human;
    if (human_options.calibration.target_height_m <= 0) human_options.calibration.target_height_m = setup.map.height;
    run.human = hn::build_human_take(read_marker_file(input), human_options);
    const hn::HumanTake& human = run.human;
    check_transferable(human, input);
    const double rate = human.markers.rate_hz();

    eval::RetargetMetrics& m = run.metrics;
    m.robot = setup.model.name;
    m.input = input;
    m.urdf = setup.urdf, m.map_origin = setup.map_origin, m.stack_file = setup.stack.file;
    m.waist_heading = setup.stack.heading(retarget::TargetKind::waist);
    m.frames = int(human.hn.size());
    m.rate_hz = rate;
    m.duration_s = double(human.hn.size() - 1) / rate;
    m.human_seconds = seconds_since(t_start);

    const auto t_ik = Clock::now();
    run.mode = choose_mode(human, options);
    const bool stepping = run.mode.mode == BalanceMode::stepping;
    retarget::TakeSolver solver(human, setup, {options.ik, options.align_head, stepping});
    balance::BalancePlan plan;
    if (stepping) {
        // The feet are planned from the starting posture's soles; the robot's approach then goes
        // to the first planned footprints, and the CoM is planned again from where the approach
        // left it (the feet do not depend on the CoM's start).
        balance::SteppingOptions stepping_options = options.stepping;
        if (setup.map.step_limits.max_height > 0) stepping_options.swing.max_height_m = setup.map.step_limits.max_height;
        const balance::FootstepLimits limits = footstep_limits(setup.map.step_limits);
        robot::RobotData data(setup.model);
        robot::forward_kinematics(setup.model, data, setup.q_start);
        robot::center_of_mass(setup.model, data);
        balance::RobotFeetStart start = retarget::feet_start(setup, data);
        const balance::BalancePlan feet = balance::plan_stepping_take(human.hn, rate, start, limits, stepping_options);
        const balance::PlanFrame* first = !feet.lead_in.empty() ? &feet.lead_in.front()
                                          : !feet.frames.empty() ? &feet.frames.front()
                                                                 : nullptr;
        const balance::RobotFeetStart approached = solver.approach(first);
        start.com = approached.com, start.com_height_m = approached.com_height_m;
        plan = balance::plan_stepping_take(human.hn, rate, start, limits, stepping_options, &run.stepping);
    } else {
        plan = balance::plan_feet_fixed(human.hn, 1.0 / rate, solver.approach(), {options.stance, options.com});
    }
    run.solved = solver.solve(plan);
    m.ik_seconds = seconds_since(t_ik);

    const auto t_eval = Clock::now();
    evaluate_solved_take(setup, run.solved, options.ik, {options.check_self_collisions, options.self_collision}, m);
    m.feet_fixed = eval::check_feet_fixed(human.hn, human.calibration.scale, rate, m.violations.frames_at_velocity_limit);
    m.evaluation_seconds = seconds_since(t_eval);
    m.frames_per_second = double(m.frames) / seconds_since(t_start);
    m.notes = human.notes;
    m.notes.insert(m.notes.end(), setup.notes.begin(), setup.notes.end());
    if (options.align_head) m.notes.push_back("head target aligned on the robot's head at the standing posture");
    m.notes.push_back("mode: " + run.mode.why);
    m.notes.insert(m.notes.end(), run.solved.plan.notes.begin(), run.solved.plan.notes.end());
    return run;
}

RetargetSummary retarget_take(const std::string& input, const retarget::RobotSetup& setup, const RetargetOptions& options,
                              const std::filesystem::path& out_dir) {
    const RetargetRun run = run_retarget(input, setup, options);
    const eval::RetargetMetrics& m = run.metrics;
    const RobotMotion motion = to_motion(setup, run.solved.q, run.solved.rate_hz);
    write_motion_csv(motion, (out_dir / "motion.csv").string());
    write_motion_json(motion, provenance(input, setup, options, run.human, run.solved.plan.mode), (out_dir / "motion.json").string());
    retarget::write_targets_csv(run.solved.targets, run.solved.rate_hz, (out_dir / "targets.csv").string());
    write_tracking_csv(setup, run.solved, (out_dir / "tracking.csv").string());
    const nlohmann::json metrics = eval::metrics_to_json(m);
    write_file_atomically((out_dir / "metrics.json").string(), [&](std::ostream& o) { o << metrics.dump(2) << '\n'; });
    if (options.write_report) report::write_retarget_report(m, (out_dir / "report.md").string());
    if (run.mode.mode == BalanceMode::stepping) {
        balance::write_stances_csv((out_dir / "stances.csv").string(), run.stepping.phases);
        balance::write_footprints_csv((out_dir / "footprints.csv").string(), run.stepping.footprints);
    }

    RetargetSummary summary;
    summary.metrics = m;
    summary.frames = m.frames;
    summary.rate_hz = run.solved.rate_hz;
    summary.duration_s = m.duration_s;
    summary.notes = m.notes;
    return summary;
}

}  // namespace mimic::pipeline
