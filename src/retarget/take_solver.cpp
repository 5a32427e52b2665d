#include "src/retarget/take_solver.hpp"

#include <algorithm>
#include <chrono>
#include <numbers>

#include "src/retarget/arm_reach.hpp"
#include "src/retarget/direction_reach.hpp"

namespace mimic::retarget {

namespace {

// Head offset of TakeSolverOptions::align_head: robot head at the start minus the mean HN head
// over the standing interval (or the first frame).
Eigen::Vector3d head_offset(const hn::HumanTake& human, const FrameTargets& start) {
    const std::size_t begin = human.calibration.stand_begin;
    const std::size_t end = std::max(human.calibration.stand_end, begin + 1);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (std::size_t i = begin; i < end && i < human.hn.size(); ++i) {
        if (!human.hn[i].is_valid(hn::HnElement::head_position)) continue;
        sum += human.hn[i][hn::HnElement::head_position];
        ++n;
    }
    return n > 0 ? Eigen::Vector3d(start.head_position - sum / n) : Eigen::Vector3d::Zero();
}

// The targets of one frame: the HN targets with the plan's feet, CoM, stance and upper-body shift.
void apply_plan(const balance::PlanFrame& p, FrameTargets& frame) {
    frame.stance = p.stance;
    frame.com = p.com;
    frame.left_foot = p.left_foot, frame.right_foot = p.right_foot;
    frame.left_contact = p.left_contact, frame.right_contact = p.right_contact;
    if (p.target_shift != Eigen::Vector2d::Zero()) {
        const Eigen::Vector3d shift(p.target_shift.x(), p.target_shift.y(), 0.0);
        frame.head_position += shift;
        frame.left_wrist.p += shift;
        frame.right_wrist.p += shift;
    }
}

}  // namespace

TakeSolver::TakeSolver(const hn::HumanTake& human, const RobotSetup& setup, const TakeSolverOptions& options)
    : human_(&human),
      setup_(&setup),
      options_(options),
      solver_(setup, options.ik, options.stepping ? setup.stepping_stack : setup.stack),
      q_(setup.q_start) {}

balance::RobotFeetStart TakeSolver::approach(const balance::PlanFrame* feet) {
    const RobotSetup& s = *setup_;
    const double dt = 1.0 / human_->markers.rate_hz();
    solver_.update(q_);
    targets_ = robot_features(s, solver_.data());  // the feet held where the starting posture has them
    if (feet) targets_.left_foot = feet->left_foot, targets_.right_foot = feet->right_foot;
    head_offset_ = options_.align_head ? head_offset(*human_, targets_) : Eigen::Vector3d::Zero();
    if (!human_->hn.empty()) update_targets(human_->hn.front(), s, head_offset_, targets_, held_);
    // The motion starts where the robot has converged on the first frame's targets, not at its
    // starting posture: reaching the first pose is the controller's slow approach before it plays
    // a trajectory (hrpsys's goto). The approach is solved as up to 2 s of frames on the first
    // targets with the usual velocity budget, so it stays a continuous path from the starting
    // posture (one big unbounded step can land in a twisted solution); it is not part of the
    // output.
    //
    // During the approach the CoM and the head position follow the robot instead of leading it:
    // the first pose (the arms where the performer holds them) moves the robot's CoM, and a CoM
    // held where the starting posture had it would have to be paid for by the levels below
    // (HRP-2: 10 DoF between waist and head for 11 rows of CoM, head position and orientations,
    // so the head pitched 19 deg down on a standing trial). The balance plan then starts from the
    // first pose's CoM and the head target from its head (align_head), so the first frame's
    // targets are consistent.
    // A plan's first frame moves the feet (a stepping take that starts mid-walk) and carries the
    // upper body with its CoM; the approach solves those targets, its CoM free.
    FrameTargets frame = targets_;
    if (feet) {
        const Eigen::Vector2d com = frame.com;
        apply_plan(*feet, frame);
        frame.com = com;  // free during the approach anyway; the plan starts from where it ends
        frame.stance = targets_.stance;
    }
    Eigen::VectorXd before = q_;
    solver_.free_com_and_head(options_.align_head);
    for (int k = 0; k < int(2.0 / dt); ++k) {
        before = q_;
        // Each approach frame settles (no early stop on a crawling level) and the approach ends
        // when a frame no longer moves: then q is the first frame's fixed point.
        solver_.solve(frame, dt, q_, 0, true);
        if ((q_ - before).cwiseAbs().maxCoeff() < 1e-6) break;
    }
    solver_.free_com_and_head(false);
    solver_.reset_velocity();
    const FrameTargets robot = robot_features(s, solver_.data());
    if (options_.align_head) {
        // The head target becomes the robot's head (targets_ holds it without the plan's shift).
        const Eigen::Vector3d shift = frame.head_position - targets_.head_position;
        head_offset_ += robot.head_position - frame.head_position;
        targets_.head_position = robot.head_position - shift;
        approach_shift_ = shift.head<2>();
    }
    approached_ = true;
    // The CoM where the approach left it; the feet where they were held (the plan's, not where
    // the approach's last iterate put them).
    balance::RobotFeetStart start = feet_start(s, solver_.data());
    start.left_foot = targets_.left_foot, start.right_foot = targets_.right_foot;
    return start;
}

SolvedTake TakeSolver::solve(const balance::BalancePlan& plan) {
    using Clock = std::chrono::steady_clock;
    if (!approached_) approach();
    const RobotSetup& s = *setup_;
    const double dt = 1.0 / human_->markers.rate_hz();
    const std::size_t n = std::min(human_->hn.size(), plan.frames.size());
    SolvedTake out;
    out.rate_hz = human_->markers.rate_hz();
    out.plan = plan;
    out.q.resize(s.model.nq, Eigen::Index(n));
    out.targets.resize(n), out.achieved.resize(n);
    out.left_reachable.resize(n), out.right_reachable.resize(n);
    out.left_beyond_length.resize(n), out.right_beyond_length.resize(n);
    out.chest_in_range.resize(n), out.head_in_range.resize(n);
    out.ik_us.resize(n);
    out.iterations.resize(n);

    ArmReachCheck left_reach(s, s.left_wrist_frame, s.map.left_wrist.offset, s.left_arm);
    ArmReachCheck right_reach(s, s.right_wrist_frame, s.map.right_wrist.offset, s.right_arm);
    DirectionReachCheck chest_reach(s, s.chest_frame, s.waist_frame, s.map.chest.forward);
    DirectionReachCheck head_reach(s, s.head_frame, s.chest_frame, s.map.head.forward);
    SolveCounts& counts = out.counts;
    double iterations = 0;
    Eigen::VectorXd q_previous = q_;  // allocated once: the frame loop allocates nothing
    // The head was aligned on the robot's head under the approach's shift; the plan's first frame
    // may carry another (its CoM planned from where the approach left it): the head target moves
    // by the difference, so the first frame played has the robot's own head.
    const balance::PlanFrame* first = !plan.lead_in.empty() ? &plan.lead_in.front() : !plan.frames.empty() ? &plan.frames.front() : nullptr;
    if (options_.align_head && first && first->target_shift != approach_shift_) {
        const Eigen::Vector2d d = approach_shift_ - first->target_shift;
        targets_.head_position += Eigen::Vector3d(d.x(), d.y(), 0.0);
        head_offset_ += Eigen::Vector3d(d.x(), d.y(), 0.0);
        approach_shift_ = first->target_shift;
    }
    // The plan's lead-in (a stepping plan's CoM starting from rest before frame 0): played on
    // frame 0's upper-body targets, not part of the motion.
    for (const balance::PlanFrame& p : plan.lead_in) {
        FrameTargets frame = targets_;
        apply_plan(p, frame);
        q_previous = q_;
        solver_.solve(frame, dt, q_);
        if (!q_.allFinite()) q_ = q_previous, solver_.update(q_);
    }
    for (std::size_t i = 0; i < n; ++i) {
        const balance::PlanFrame& p = plan.frames[i];
        // Frame 0's HN targets were set by the approach. targets_ keeps the HN targets as they
        // are (a held one stays unshifted); `frame` adds the plan's feet, CoM and shift.
        if (i > 0) update_targets(human_->hn[i], s, head_offset_, targets_, held_);
        FrameTargets& frame = out.targets[i];
        frame = targets_;
        apply_plan(p, frame);

        q_previous = q_;
        const auto t0 = Clock::now();
        const FrameSolveStats stats = solver_.solve(frame, dt, q_);
        out.ik_us[i] = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
        if (!q_.allFinite()) {
            // Never a NaN in the output: keep the previous posture (counted; should not happen).
            q_ = q_previous;
            solver_.update(q_);
            ++counts.non_finite_frames;
        }
        iterations += stats.iterations;
        out.iterations[i] = stats.iterations;
        counts.iterations_max = std::max(counts.iterations_max, stats.iterations);
        if (stats.iterations >= options_.ik.max_iterations) ++counts.frames_at_iteration_cap;
        if (!stats.converged) ++counts.frames_not_converged;

        out.q.col(Eigen::Index(i)) = q_;
        out.achieved[i] = robot_features(s, solver_.data());
        const auto& d = solver_.data();
        const double left_d = (frame.left_wrist.p - d.oMi[std::size_t(s.left_arm.shoulder_body)].p).norm();
        const double right_d = (frame.right_wrist.p - d.oMi[std::size_t(s.right_arm.shoulder_body)].p).norm();
        out.left_beyond_length[i] = left_d > s.left_arm.length_m;
        out.right_beyond_length[i] = right_d > s.right_arm.length_m;
        // Reachable: the solution is there already, or the arm alone gets there (the check runs
        // only on the frames the solution misses by more than its tolerance).
        auto reachable = [&](ArmReachCheck& check, const Eigen::Vector3d& target, const Eigen::Vector3d& reached) {
            return (target - reached).norm() <= check.tolerance_m || check.residual(d, q_, target) <= check.tolerance_m;
        };
        out.left_reachable[i] = reachable(left_reach, frame.left_wrist.p, out.achieved[i].left_wrist.p);
        out.right_reachable[i] = reachable(right_reach, frame.right_wrist.p, out.achieved[i].right_wrist.p);
        auto in_range = [&](DirectionReachCheck& check, TargetKind kind, const Eigen::Vector3d& target,
                            const Eigen::Vector3d& reached) {
            return direction_error_deg(s, kind, target, reached) * std::numbers::pi / 180.0 <= check.tolerance_rad ||
                   check.residual(d, q_, target) <= check.tolerance_rad;
        };
        out.chest_in_range[i] = in_range(chest_reach, TargetKind::chest, frame.chest, out.achieved[i].chest);
        out.head_in_range[i] = in_range(head_reach, TargetKind::head, frame.head, out.achieved[i].head);
    }
    counts.iterations_mean = n > 0 ? iterations / double(n) : 0.0;
    counts.held = held_;
    return out;
}

}  // namespace mimic::retarget
