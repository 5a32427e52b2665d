#include "src/retarget/frame_solver.hpp"

#include <algorithm>
#include <limits>

#include "src/robot/center_of_mass.hpp"
#include "src/robot/configuration.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/frame_jacobian.hpp"

namespace mimic::retarget {

namespace {

bool avoids(const RobotSetup& setup, const TaskStack& stack, const FrameSolverOptions& options) {
    return options.avoid_self_collision && setup.self_collision && options.collision_rows > 0 && stack.levels.size() > 2;
}

int count_levels(const RobotSetup& setup, const TaskStack& stack, const FrameSolverOptions& options) {
    return static_cast<int>(stack.levels.size()) + (avoids(setup, stack, options) ? 1 : 0);
}

int count_rows(const RobotSetup& setup, const TaskStack& stack, const FrameSolverOptions& options) {
    return stack.total_rows(setup.model.num_joints()) + (avoids(setup, stack, options) ? options.collision_rows : 0);
}

}  // namespace

FrameSolver::FrameSolver(const RobotSetup& setup, const FrameSolverOptions& options)
    : FrameSolver(setup, options, setup.stack) {}

FrameSolver::FrameSolver(const RobotSetup& setup, const FrameSolverOptions& options, const TaskStack& stack)
    : setup_(&setup),
      options_(options),
      data_(setup.model),
      problem_(setup.model.nv, count_rows(setup, stack, options), count_levels(setup, stack, options)),
      solver_(setup.model.nv, count_rows(setup, stack, options), count_levels(setup, stack, options), options.solver),
      no_speed_limit_(Eigen::VectorXd::Constant(setup.model.num_joints(), std::numeric_limits<double>::infinity())),
      step_limit_(Eigen::VectorXd::Constant(setup.model.num_joints(), options.max_step > 0 ? options.max_step : std::numeric_limits<double>::infinity())),
      joint_velocity_(Eigen::VectorXd::Zero(setup.model.num_joints())),
      q_before_(setup.model.nq),
      frame_motion_(Eigen::VectorXd::Zero(setup.model.nv)),
      level_error_(Eigen::VectorXd::Zero(count_levels(setup, stack, options))),
      previous_level_error_(Eigen::VectorXd::Zero(count_levels(setup, stack, options))) {
    const auto& m = setup.model;
    const auto& map = setup.map;
    for (const int wrist_frame : {setup.left_wrist_frame, setup.right_wrist_frame}) {
        const int shoulder = wrist_frame == setup.left_wrist_frame ? setup.left_arm.shoulder_body : setup.right_arm.shoulder_body;
        for (int b = m.frames[std::size_t(wrist_frame)].body; b >= shoulder && b > 0; b = m.bodies[std::size_t(b)].parent)
            arm_columns_.push_back(m.bodies[std::size_t(b)].iv);
    }
    int level = 0;
    for (const auto& tasks : stack.levels) {
        int row = 0;
        for (const TaskSpec& spec : tasks) {
            std::unique_ptr<ik::Task> task;
            switch (spec.target) {
                case TargetKind::left_foot:
                    task = std::make_unique<ik::PoseTask>(m, setup.left_foot_frame);
                    left_foot_ = static_cast<ik::PoseTask*>(task.get());
                    break;
                case TargetKind::right_foot:
                    task = std::make_unique<ik::PoseTask>(m, setup.right_foot_frame);
                    right_foot_ = static_cast<ik::PoseTask*>(task.get());
                    break;
                case TargetKind::com:
                    task = std::make_unique<ik::ComGroundTask>(m);
                    com_ = static_cast<ik::ComGroundTask*>(task.get());
                    com_level_ = level;
                    break;
                case TargetKind::head_position:
                    task = std::make_unique<PointPositionTask>(m, setup.head_frame, map.head.offset);
                    head_position_ = static_cast<PointPositionTask*>(task.get());
                    break;
                case TargetKind::left_wrist:
                    task = wrist_task(m, setup.left_wrist_frame, map.left_wrist.offset, setup.left_arm, left_reach_);
                    left_wrist_ = static_cast<PointPoseTask*>(task.get());
                    break;
                case TargetKind::right_wrist:
                    task = wrist_task(m, setup.right_wrist_frame, map.right_wrist.offset, setup.right_arm, right_reach_);
                    right_wrist_ = static_cast<PointPoseTask*>(task.get());
                    break;
                case TargetKind::chest:
                    task = direction_task(m, setup.chest_frame, map.chest.forward, spec.heading, chest_target_);
                    break;
                case TargetKind::waist:
                    task = direction_task(m, setup.waist_frame, map.waist.forward, spec.heading, waist_target_);
                    break;
                case TargetKind::head:
                    task = direction_task(m, setup.head_frame, map.head.forward, spec.heading, head_target_);
                    break;
                case TargetKind::posture:
                    task = std::make_unique<ik::PostureTask>(m, setup.q_start.tail(m.num_joints()));
                    break;
                case TargetKind::count: break;
            }
            task->gain = spec.gain;
            Eigen::VectorXd weights;
            if (!spec.weights.empty()) weights = Eigen::Map<const Eigen::VectorXd>(spec.weights.data(), Eigen::Index(spec.weights.size()));
            slots_.push_back({task.get(), level, row, spec.weight, weights});
            row += task->dimension();
            owned_.push_back(std::move(task));
        }
        level_rows_.push_back(row);
        ++level;
    }
    if (avoids(setup, stack, options_)) {
        // The collision level goes right below the feet, the CoM and the head position: every later
        // level moves down. Measured on hrp2 cmu_02_05 (docs/retarget.md): above the CoM it moved
        // the CoM 2.3 mm; right below the CoM the head position was 5.9 mm instead of 1.9; below
        // the wrists it let them push the arms into the chest (1161 frames colliding).
        collision_level_ = 2;
        for (const Slot& s : slots_)
            if (s.task == left_foot_ || s.task == right_foot_ || s.task == com_ || s.task == head_position_)
                collision_level_ = std::max(collision_level_, s.level + 1);
        for (Slot& s : slots_)
            if (s.level >= collision_level_) ++s.level;
        if (com_level_ >= collision_level_) ++com_level_;
        level_rows_.insert(level_rows_.begin() + collision_level_, options_.collision_rows);
        distance_ = std::make_unique<collision::CollisionDistance>(
            *setup.self_collision,
            collision::CollisionDistanceOptions{std::max(options_.collision_influence_m, options_.collision_margin_m) + 0.01});
        closest_.reserve(distance_->collision_model().links.size() * distance_->collision_model().links.size());
        collision_bound_ = Eigen::VectorXd::Zero(options_.collision_rows);
        // A pair that the starting posture already holds closer than the margin (G1's upper arms
        // by its torso) keeps the distance it starts with, less 5 mm: the rows forbid coming
        // closer than the robot's own rest geometry, they do not push its arms out of it.
        pair_margin_.assign(setup.self_collision->tested_pairs().size(), options_.collision_margin_m);
        update(setup.q_start);
        for (const collision::PairDistance& p : distance_->compute(data_))
            pair_margin_[std::size_t(p.pair)] = std::min(options_.collision_margin_m, std::max(0.0, p.distance - 0.005));
    }
}

// The chest, waist or head task: a heading (HeadingTask, the stack's "type": "heading"), the angle
// error (DirectionTask) or the thesis's cross product (FrameSolverOptions::cross_product_directions);
// `target` is pointed at the task's target vector.
std::unique_ptr<ik::Task> FrameSolver::direction_task(const robot::RobotModel& m, int frame, const Eigen::Vector3d& axis,
                                                      bool heading, Eigen::Vector3d*& target) const {
    const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
    if (heading) {
        auto task = std::make_unique<HeadingTask>(m, frame, axis, x);
        target = &task->target;
        return task;
    }
    if (options_.cross_product_directions) {
        auto task = std::make_unique<ik::OrientationVectorTask>(m, frame, axis, x);
        target = &task->target;
        return task;
    }
    auto task = std::make_unique<DirectionTask>(m, frame, axis, x);
    target = &task->target;
    return task;
}

// A wrist's 6D task: the point pose, or with limit_wrist_reach the reach-limited one (`limited`
// pointed at it).
std::unique_ptr<ik::Task> FrameSolver::wrist_task(const robot::RobotModel& m, int frame, const Eigen::Vector3d& offset,
                                                  const ArmReach& arm, ReachLimitedPoseTask*& limited) const {
    if (!options_.limit_wrist_reach) return std::make_unique<PointPoseTask>(m, frame, offset);
    auto task = std::make_unique<ReachLimitedPoseTask>(m, frame, offset, arm.reach_body, arm.reach_m,
                                                       options_.reach_blend_m);
    limited = task.get();
    return task;
}

void FrameSolver::update(const Eigen::VectorXd& q) {
    robot::forward_kinematics(setup_->model, data_, q);
    robot::compute_joint_jacobians(setup_->model, data_);
    robot::center_of_mass(setup_->model, data_);
}

void FrameSolver::set_targets(const FrameTargets& t) {
    if (left_foot_) left_foot_->target = t.left_foot;
    if (right_foot_) right_foot_->target = t.right_foot;
    left_contact_ = t.left_contact, right_contact_ = t.right_contact;
    if (com_) com_->target = t.com;
    if (head_position_) head_position_->target = t.head_position;
    if (left_wrist_) left_wrist_->target = t.left_wrist;
    if (right_wrist_) right_wrist_->target = t.right_wrist;
    if (left_reach_) left_reach_->goal = t.left_wrist;
    if (right_reach_) right_reach_->goal = t.right_wrist;
    if (chest_target_) *chest_target_ = t.chest;
    if (waist_target_) *waist_target_ = t.waist;
    if (head_target_) *head_target_ = t.head;
}

// Kinematics at q, every level filled; returns the largest task error (max norm, before gains).
double FrameSolver::fill(const Eigen::VectorXd& q) {
    update(q);
    problem_.clear();
    for (const int rows : level_rows_) problem_.add_level(rows);
    double worst = 0.0;
    level_error_.setZero();
    for (const Slot& s : slots_) {
        s.task->fill(setup_->model, data_, q, problem_, s.level, s.first_row);
        const int d = s.task->dimension();
        const double e = problem_.target(s.level).segment(s.first_row, d).cwiseAbs().maxCoeff() / s.task->gain;
        if (free_com_and_head_ && (s.task == com_ || s.task == head_position_)) {
            problem_.weights(s.level).segment(s.first_row, d).setZero();
            continue;
        }
        worst = std::max(worst, e);
        level_error_[s.level] = std::max(level_error_[s.level], e);
        if (s.weights.size() == d) problem_.weights(s.level).segment(s.first_row, d) = s.weights;
        else if (s.weight != 1.0) problem_.weights(s.level).segment(s.first_row, d).setConstant(s.weight);
        if ((s.task == left_foot_ && !left_contact_) || (s.task == right_foot_ && !right_contact_))
            problem_.weights(s.level).segment(s.first_row, d) *= options_.swing_foot_weight;
    }
    if (distance_) {
        fill_collision_rows();
        const double e = problem_.target(collision_level_).cwiseAbs().maxCoeff();
        worst = std::max(worst, e);
        level_error_[collision_level_] = e;
    }
    return worst;
}

// The pairs within the influence distance, the closest first, one row each, all inactive (weight
// 0, target 0) until activate_collision_rows() finds the step breaking their bound.
void FrameSolver::fill_collision_rows() {
    const auto& pairs = distance_->compute(data_);
    closest_.clear();
    for (const auto& p : pairs)
        if (p.distance < options_.collision_influence_m) closest_.push_back(&p);
    std::sort(closest_.begin(), closest_.end(), [](const auto* a, const auto* b) { return a->distance < b->distance; });
    const int rows = options_.collision_rows;
    collision_pairs_ = std::min(rows, int(closest_.size()));
    auto jac = problem_.jacobian(collision_level_);
    problem_.target(collision_level_).setZero();
    problem_.weights(collision_level_).setZero();
    for (int r = 0; r < rows; ++r) {
        if (r < collision_pairs_) {
            const collision::PairDistance& p = *closest_[std::size_t(r)];
            collision::CollisionDistance::jacobian_row(setup_->model, data_, p, jac.row(r));
            collision_bound_[r] = -options_.collision_damper * (p.distance - pair_margin_[std::size_t(p.pair)]);
        } else {
            jac.row(r).setZero();
            collision_bound_[r] = 0.0;
        }
    }
}

int FrameSolver::activate_collision_rows(const Eigen::VectorXd& step) {
    auto jac = problem_.jacobian(collision_level_);
    auto target = problem_.target(collision_level_);
    auto weights = problem_.weights(collision_level_);
    int activated = 0;
    for (int r = 0; r < collision_pairs_; ++r) {
        if (weights[r] > 0.0) continue;
        if (jac.row(r).dot(step) < collision_bound_[r] - 1e-9) {
            weights[r] = 1.0;
            target[r] = collision_bound_[r];
            ++activated;
        }
    }
    return activated;
}

FrameSolveStats FrameSolver::solve(const FrameTargets& targets, double dt, Eigen::VectorXd& q, int max_iterations,
                                   bool settle) {
    const int cap = max_iterations > 0 ? max_iterations : options_.max_iterations;
    const double stall_ratio = settle ? 1.0 - 1e-9 : options_.stall_ratio;
    set_targets(targets);
    const int nj = setup_->model.num_joints();
    lo_ = setup_->q_min.cwiseMax(q.tail(nj) - setup_->v_max * dt);
    hi_ = setup_->q_max.cwiseMin(q.tail(nj) + setup_->v_max * dt);
    for (int j = 0; j < nj; ++j) {
        if (setup_->locked[std::size_t(j)]) {
            lo_[j] = hi_[j] = q[7 + j];
            continue;
        }
        const double a_max = options_.max_acceleration > 0                                ? options_.max_acceleration
                             : options_.robot_acceleration_bound && setup_->a_max.size() == nj ? setup_->a_max[j]
                                                                                              : std::numeric_limits<double>::infinity();
        if (!std::isfinite(a_max)) continue;
        const double dv = a_max * dt;
        // The box always holds the joint still (q_prev): stopping is never refused. A greedy
        // per-frame solver cannot plan its braking, so a box that excluded it kept a joint moving
        // past its target and the posture ran away (the standing trial 1.2 m off). Speeding up,
        // and so reversing after the stop, stays within a_max.
        const double lo_a = std::min(q[7 + j], q[7 + j] + (joint_velocity_[j] - dv) * dt);
        const double hi_a = std::max(q[7 + j], q[7 + j] + (joint_velocity_[j] + dv) * dt);
        const double lo_pv = lo_[j], hi_pv = hi_[j];
        lo_[j] = std::clamp(lo_a, lo_pv, hi_pv);
        hi_[j] = std::clamp(hi_a, lo_pv, hi_pv);
    }
    q_before_ = q;
    if (options_.predict) {
        // q (+) the last frame's motion, the joints clamped into this frame's box (the base is free).
        robot::integrate(setup_->model, q, frame_motion_, q);
        q.tail(nj) = q.tail(nj).cwiseMax(lo_).cwiseMin(hi_);
        frame_motion_.tail(nj) = q.tail(nj) - q_before_.tail(nj);
    } else {
        frame_motion_.setZero();
    }
    FrameSolveStats stats;
    stats.max_error = fill(q);
    for (;;) {
        if (stats.max_error < options_.tolerance) {
            stats.converged = true;
            break;
        }
        if (stats.iterations >= cap) break;
        previous_level_error_ = level_error_;
        ik::set_step_bounds(problem_, q.tail(nj), lo_, hi_, step_limit_, 1.0);
        if (options_.com_yields_arm_bounds && com_level_ >= 0) {
            for (const int v : arm_columns_)
                if (problem_.step_min()[v] >= 0.0 || problem_.step_max()[v] <= 0.0) problem_.jacobian(com_level_).col(v).setZero();
        }
        solver_.solve(problem_);
        int active_rows = 0;
        for (int pass = 0; distance_ && pass < options_.collision_passes; ++pass) {
            const int activated = activate_collision_rows(solver_.step());
            if (activated == 0) break;
            active_rows += activated;
            solver_.solve(problem_);
        }
        stats.collision_rows = std::max(stats.collision_rows, active_rows);
        robot::integrate(setup_->model, q, solver_.step(), q);
        frame_motion_ += solver_.step();
        ++stats.iterations;
        const double step = solver_.step().cwiseAbs().maxCoeff();
        stats.max_error = fill(q);
        bool converging = false;
        for (Eigen::Index l = 0; l < level_error_.size() && !converging; ++l)
            converging = level_error_[l] >= options_.tolerance && level_error_[l] < stall_ratio * previous_level_error_[l];
        if (!converging || step < options_.min_step) {
            stats.converged = true;
            break;
        }
    }
    joint_velocity_ = (q.tail(nj) - q_before_.tail(nj)) / dt;
    stats.left_reach_limited = left_reach_ && left_reach_->limited;
    stats.right_reach_limited = right_reach_ && right_reach_->limited;
    return stats;
}

}  // namespace mimic::retarget
