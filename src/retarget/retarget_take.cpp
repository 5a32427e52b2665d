#include "src/retarget/retarget_take.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include <nlohmann/json.hpp>

#include "formats/atomic_file.hpp"
#include "formats/capture_file.hpp"
#include "formats/format_error.hpp"
#include "formats/motion_csv.hpp"
#include "formats/motion_json.hpp"
#include "src/core/version.hpp"
#include "src/eval/finite_differences.hpp"
#include "src/eval/multibody_zmp.hpp"
#include "src/eval/support_polygon.hpp"
#include "src/report/retarget_report.hpp"
#include "src/retarget/arm_reach.hpp"
#include "src/retarget/direction_reach.hpp"
#include "src/retarget/targets_csv.hpp"
#include "src/robot/center_of_mass.hpp"
#include "src/robot/forward_kinematics.hpp"

namespace mimic::retarget {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A take the stack cannot follow: an HN element that a task needs is never seen.
void check_transferable(const HumanTake& human, const std::string& input) {
    if (human.hn.size() < 2) throw FormatError(input, "fewer than 2 frames: nothing to retarget");
    struct Need {
        HnElement element;
        const char* what;
    };
    const Need needs[] = {
        {HnElement::head_position, "the head (head markers)"},
        {HnElement::left_hand, "the left wrist (left hand/wrist markers)"},
        {HnElement::right_hand, "the right wrist (right hand/wrist markers)"},
        {HnElement::left_arm_normal, "the left arm plane (left shoulder, elbow and wrist markers)"},
        {HnElement::right_arm_normal, "the right arm plane (right shoulder, elbow and wrist markers)"},
        {HnElement::chest_normal, "the chest (chest and back markers)"},
        {HnElement::waist_forward, "the waist (pelvis markers)"},
    };
    std::string missing;
    for (const Need& n : needs) {
        const bool seen = std::any_of(human.hn.begin(), human.hn.end(), [&](const HnFrame& f) { return f.is_valid(n.element); });
        if (!seen) missing += (missing.empty() ? "" : ", ") + std::string(n.what);
    }
    if (!missing.empty()) throw FormatError(input, "cannot retarget: no frame has " + missing);
}

Eigen::Vector2d sole_centre(const RobotSetup& s, int first_corner) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int k = 0; k < 4; ++k) c += s.sole_corners[std::size_t(first_corner + k)];
    return c / 4.0;
}

// Head offset of RetargetOptions::align_head: robot head at the start minus the mean HN head over
// the standing interval (or the first frame).
Eigen::Vector3d head_offset(const HumanTake& human, const FrameTargets& start) {
    const std::size_t begin = human.calibration.stand_begin;
    const std::size_t end = std::max(human.calibration.stand_end, begin + 1);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (std::size_t i = begin; i < end && i < human.hn.size(); ++i) {
        if (!human.hn[i].is_valid(HnElement::head_position)) continue;
        sum += human.hn[i][HnElement::head_position];
        ++n;
    }
    return n > 0 ? Eigen::Vector3d(start.head_position - sum / n) : Eigen::Vector3d::Zero();
}

// The chest, waist or head error (deg) as the metrics measure it: a heading task's horizontal
// directions, else the vectors (eval::direction_parts).
double direction_deg(const RobotSetup& s, TargetKind kind, const Eigen::Vector3d& target, const Eigen::Vector3d& robot) {
    return eval::direction_parts(target, robot, s.stack.heading(kind)).angle * 180.0 / std::numbers::pi;
}

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, std::size_t(p * double(v.size())))];
}

struct Solved {
    Eigen::MatrixXd q;                    // nq x frames
    std::vector<FrameTargets> targets;
    std::vector<FrameTargets> robot;      // the robot's features per frame
    std::vector<char> left_reachable, right_reachable;     // the arm alone reaches the target (ArmReachCheck)
    std::vector<char> left_beyond_length, right_beyond_length;  // the target is further than the arm's length
    std::vector<char> chest_in_range, head_in_range;  // their own joints reach the target (DirectionReachCheck)
    std::vector<double> ik_us;
    std::vector<int> iterations;
    std::vector<Eigen::Vector2d> zmp;    // per frame; frames without a ZMP hold (0, 0), never read
    // Signed distance to the support polygon; NaN where the ZMP is left out (the feet unloaded,
    // dynamics_metrics), so that no file shows a margin for it.
    std::vector<double> zmp_margin;
};

// tracking.csv: per frame, the stance, the task errors (m, deg), the solver's iterations, whether
// each wrist target is within reach, and the multi-body ZMP with its margin: the data behind the
// RMS figures, for plots. The ZMP cells are empty on frames whose ZMP is left out (the feet
// unloaded): a number there, even 0, would read as a margin.
void write_tracking_csv(const RobotSetup& s, const Solved& solved, double rate_hz, const std::string& path) {
    write_file_atomically(path, [&](std::ostream& out) {
        out.imbue(std::locale::classic());
        out.precision(6);
        out << "time,stance,com_error_m,head_error_m,left_wrist_error_m,right_wrist_error_m,left_wrist_deg,"
               "right_wrist_deg,chest_deg,waist_deg,head_deg,iterations,left_reachable,right_reachable,zmp_x,zmp_y,"
               "zmp_margin_m\n";
        for (std::size_t i = 0; i < solved.targets.size(); ++i) {
            const FrameTargets& t = solved.targets[i];
            const FrameTargets& r = solved.robot[i];
            out << double(i) / rate_hz << ',' << balance::stance_name(t.stance) << ',' << (t.com - r.com).norm() << ','
                << (t.head_position - r.head_position).norm() << ',' << (t.left_wrist.p - r.left_wrist.p).norm() << ','
                << (t.right_wrist.p - r.right_wrist.p).norm() << ','
                << eval::rotation_angle_deg(t.left_wrist.R, r.left_wrist.R) << ','
                << eval::rotation_angle_deg(t.right_wrist.R, r.right_wrist.R) << ','
                << direction_deg(s, TargetKind::chest, t.chest, r.chest) << ','
                << direction_deg(s, TargetKind::waist, t.waist, r.waist) << ','
                << direction_deg(s, TargetKind::head, t.head, r.head) << ',' << solved.iterations[i] << ','
                << int(solved.left_reachable[i]) << ',' << int(solved.right_reachable[i]) << ',';
            if (std::isnan(solved.zmp_margin[i])) out << ",,\n";
            else out << solved.zmp[i].x() << ',' << solved.zmp[i].y() << ',' << solved.zmp_margin[i] << '\n';
        }
    });
}

void add_wrist(eval::WristMetrics& w, const robot::SE3& target, const robot::SE3& robot, const WristElement& map,
               bool reachable, bool beyond_length, double& worst) {
    const Eigen::Vector3d e = target.p - robot.p;
    w.beyond_arm_length_frames += beyond_length;
    w.position.add(e);
    (reachable ? w.reachable : w.unreachable).add(e);
    w.arm_normal.add(target.R * map.arm_normal, robot.R * map.arm_normal);
    w.orientation_deg.add(eval::rotation_angle_deg(target.R, robot.R));
    worst = std::max(worst, e.norm());
}

void tracking_metrics(const RobotSetup& s, const Solved& solved, eval::RetargetMetrics& m) {
    for (std::size_t i = 0; i < solved.targets.size(); ++i) {
        const FrameTargets& t = solved.targets[i];
        const FrameTargets& r = solved.robot[i];
        const Eigen::Vector2d ec = t.com - r.com;
        m.com.add(Eigen::Vector3d(ec.x(), ec.y(), 0.0));
        m.worst_com_m = std::max(m.worst_com_m, ec.norm());
        m.head_position.add(t.head_position - r.head_position);
        m.worst_head_m = std::max(m.worst_head_m, (t.head_position - r.head_position).norm());
        add_wrist(m.left_wrist, t.left_wrist, r.left_wrist, s.map.left_wrist, solved.left_reachable[i],
                  solved.left_beyond_length[i], m.worst_left_wrist_m);
        add_wrist(m.right_wrist, t.right_wrist, r.right_wrist, s.map.right_wrist, solved.right_reachable[i],
                  solved.right_beyond_length[i], m.worst_right_wrist_m);
        m.head.add(t.head, r.head, s.stack.heading(TargetKind::head));
        m.chest.add(t.chest, r.chest, s.stack.heading(TargetKind::chest));
        if (solved.head_in_range[i]) m.head_in_range.add(t.head, r.head, s.stack.heading(TargetKind::head));
        if (solved.chest_in_range[i]) m.chest_in_range.add(t.chest, r.chest, s.stack.heading(TargetKind::chest));
        m.waist.add(t.waist, r.waist, s.stack.heading(TargetKind::waist));
        m.worst_head_deg = std::max(m.worst_head_deg, direction_deg(s, TargetKind::head, t.head, r.head));
        m.worst_chest_deg = std::max(m.worst_chest_deg, direction_deg(s, TargetKind::chest, t.chest, r.chest));
        m.worst_waist_deg = std::max(m.worst_waist_deg, direction_deg(s, TargetKind::waist, t.waist, r.waist));
        if (t.stance == balance::Stance::double_support) ++m.double_support_frames;
        else ++m.single_support_frames;
    }
    m.left_wrist.arm_length_m = s.left_arm.length_m;
    m.right_wrist.arm_length_m = s.right_arm.length_m;
}

// Why self-collisions cannot be counted for this run ("" when they can): a robot without usable
// collision geometry reports that, not 0 collisions.
std::string self_collision_unchecked_reason(const RobotSetup& s, const RetargetOptions& options) {
    if (!options.check_self_collisions) return "turned off (RetargetOptions::check_self_collisions)";
    if (!s.self_collision) return "the robot's URDF has no <collision> element";
    const collision::CollisionModel& c = s.self_collision->collision_model();
    if (c.shapes.empty())
        return "none of the robot's " + std::to_string(s.model.collisions.size()) +
               " collision elements has a usable shape (" +
               (c.warnings.empty() ? std::string("no proxy") : c.warnings.front()) +
               (c.warnings.size() > 1 ? "; " + std::to_string(c.warnings.size() - 1) + " more like it" : std::string()) +
               ")";
    if (s.self_collision->tested_pairs().empty())
        return "no link pair to test (every pair with shapes is adjacent or in contact at the starting posture)";
    return "";
}

// The tracked points as streams (CoM x, y; head, left and right wrist x, y, z), of the targets and
// of what the robot achieved, and the joints' reversals and accelerations against them.
eval::MotionSmoothness smoothness(const RobotSetup& s, const Solved& solved, double dt) {
    const Eigen::Index n = solved.q.cols();
    Eigen::MatrixXd targets(11, n), achieved(11, n);
    auto stack = [](const FrameTargets& f, Eigen::Ref<Eigen::VectorXd> out) {
        out << f.com, f.head_position, f.left_wrist.p, f.right_wrist.p;
    };
    for (Eigen::Index i = 0; i < n; ++i) {
        stack(solved.targets[std::size_t(i)], targets.col(i));
        stack(solved.robot[std::size_t(i)], achieved.col(i));
    }
    const int nj = s.model.num_joints();
    eval::MotionSmoothness out = eval::measure_smoothness(solved.q.bottomRows(nj), s.v_max, dt, targets, achieved);
    for (eval::JointSmoothness& j : out.joints) j.name = s.model.joints[std::size_t(j.joint)].name;
    return out;
}

void dynamics_metrics(const RobotSetup& s, Solved& solved, double dt, const RetargetOptions& options,
                      eval::RetargetMetrics& m) {
    const int nj = s.model.num_joints();
    m.violations = eval::count_limit_violations(solved.q.bottomRows(nj), s.q_min, s.q_max, s.v_max, dt);
    m.smoothness = smoothness(s, solved, dt);
    Eigen::MatrixXd v, a;
    eval::differentiate_motion(s.model, solved.q, dt, v, a);
    const std::vector<Eigen::Vector2d> polygon =
        eval::convex_hull(std::vector<Eigen::Vector2d>(s.sole_corners.begin(), s.sole_corners.end()));
    robot::RobotData data(s.model);
    m.zmp_min_margin_m = std::numeric_limits<double>::infinity();
    solved.zmp.assign(std::size_t(solved.q.cols()), Eigen::Vector2d::Zero());
    solved.zmp_margin.assign(std::size_t(solved.q.cols()), std::numeric_limits<double>::quiet_NaN());
    // A ZMP needs the feet loaded: below a tenth of the weight the division by f_z puts it metres
    // away (cmu_02_05 on G1: -251 m), which measures the unloading, not the balance.
    const double min_normal_force = 0.1 * s.model.total_mass * s.model.gravity.norm();
    for (Eigen::Index i = 0; i < solved.q.cols(); ++i) {
        Eigen::Vector2d zmp;
        double normal_force = 0.0;
        const bool defined = eval::multibody_zmp(s.model, data, solved.q.col(i), v.col(i), a.col(i), zmp, &normal_force);
        if (!defined || normal_force < min_normal_force) {
            ++m.zmp_unloaded_frames;
            continue;
        }
        ++m.zmp_frames;
        const double margin = eval::signed_distance_to_polygon(polygon, zmp);
        solved.zmp[std::size_t(i)] = zmp;
        solved.zmp_margin[std::size_t(i)] = margin;
        if (margin >= 0) ++m.zmp_inside_frames;
        if (margin < m.zmp_min_margin_m) m.zmp_min_margin_m = margin, m.zmp_worst_frame = int(i);
    }
    if (m.zmp_frames == 0) m.zmp_min_margin_m = 0;
    std::vector<double> margins;
    for (const double margin : solved.zmp_margin)
        if (!std::isnan(margin)) margins.push_back(margin);
    m.zmp_median_margin_m = percentile(margins, 0.5);
    std::function<bool(int)> colliding;
    std::optional<collision::SelfCollisionChecker> checker;
    eval::SelfCollisionCount deepest;
    robot::RobotData collision_data(s.model);
    const std::string unchecked = options.self_collision ? std::string() : self_collision_unchecked_reason(s, options);
    if (options.self_collision) {
        colliding = [&](int i) { return options.self_collision(s, solved.q.col(i)); };
    } else if (unchecked.empty()) {
        checker.emplace(*s.self_collision);  // this call's own buffers
        colliding = [&](int i) {
            robot::forward_kinematics(s.model, collision_data, solved.q.col(i));
            const collision::SelfCollisionResult& r = checker->check(collision_data);
            if (r.colliding && r.max_depth_m > deepest.max_depth_m) {
                deepest.max_depth_m = r.max_depth_m;
                deepest.deepest_pair = r.link_a + " / " + r.link_b;
                deepest.deepest_frame = i;
            }
            return r.colliding;
        };
    }
    m.self_collisions = eval::count_self_collisions(int(solved.q.cols()), colliding);
    m.self_collisions.reason = unchecked;
    if (checker) m.self_collisions.links_not_checked = checker->collision_model().links_not_checked;
    m.self_collisions.max_depth_m = deepest.max_depth_m;
    m.self_collisions.deepest_pair = deepest.deepest_pair;
    m.self_collisions.deepest_frame = deepest.deepest_frame;
}

// What bounded the joints' accelerations (metrics.json ik.acceleration_bound).
void report_acceleration_bound(const RobotSetup& s, const FrameSolverOptions& ik, eval::RetargetMetrics& m) {
    std::vector<double> bounds;
    for (int j = 0; j < s.model.num_joints(); ++j) {
        if (s.locked[std::size_t(j)]) continue;
        const double a = ik.max_acceleration > 0                          ? ik.max_acceleration
                         : ik.robot_acceleration_bound && s.a_max.size() > j ? s.a_max[j]
                                                                              : 0.0;
        if (std::isfinite(a) && a > 0) bounds.push_back(a);
    }
    m.acceleration_bound = bounds.empty() ? "none" : ik.max_acceleration > 0 ? "option" : "robot";
    m.acceleration_bounded_joints = int(bounds.size());
    if (bounds.empty()) return;
    std::sort(bounds.begin(), bounds.end());
    m.acceleration_bound_min = bounds.front();
    m.acceleration_bound_median = bounds[bounds.size() / 2];
    m.acceleration_bound_max = bounds.back();
}

Solved solve_take(const HumanTake& human, const RobotSetup& s, const RetargetOptions& options, eval::RetargetMetrics& m) {
    const double dt = 1.0 / human.markers.rate_hz();
    const std::size_t n = human.hn.size();
    Solved out;
    out.q.resize(s.model.nq, Eigen::Index(n));
    out.targets.resize(n), out.robot.resize(n);
    out.left_reachable.resize(n), out.right_reachable.resize(n);
    out.left_beyond_length.resize(n), out.right_beyond_length.resize(n);
    out.chest_in_range.resize(n), out.head_in_range.resize(n);
    out.ik_us.resize(n);
    out.iterations.resize(n);

    FrameSolver solver(s, options.ik);
    ArmReachCheck left_reach(s, s.left_wrist_frame, s.map.left_wrist.offset, s.left_arm);
    ArmReachCheck right_reach(s, s.right_wrist_frame, s.map.right_wrist.offset, s.right_arm);
    DirectionReachCheck chest_reach(s, s.chest_frame, s.waist_frame, s.map.chest.forward);
    DirectionReachCheck head_reach(s, s.head_frame, s.chest_frame, s.map.head.forward);
    Eigen::VectorXd q = s.q_start;
    solver.update(q);
    FrameTargets targets = robot_features(s, solver.data());
    Eigen::Vector3d offset = options.align_head ? head_offset(human, targets) : Eigen::Vector3d::Zero();
    balance::StanceDetector stance(options.stance);
    balance::ComAnticipation com(options.com, targets.com, sole_centre(s, 0), sole_centre(s, 4));
    HeldCounts held;
    Eigen::Vector3d last_head = Eigen::Vector3d::Zero();
    bool has_last_head = false;
    double iterations = 0;
    Eigen::VectorXd q_previous = q;  // allocated once: the frame loop allocates nothing
    for (std::size_t i = 0; i < n; ++i) {
        const HnFrame& hn = human.hn[i];
        targets.stance = stance.step(hn, dt);
        Eigen::Vector2d head_velocity = Eigen::Vector2d::Zero();
        if (hn.is_valid(HnElement::head_position) && hn[HnElement::head_position].allFinite()) {
            if (has_last_head) head_velocity = (hn[HnElement::head_position] - last_head).head<2>() / dt;
            last_head = hn[HnElement::head_position];
            has_last_head = true;
        }
        targets.com = com.step(targets.stance, head_velocity, dt);
        update_targets(hn, s, offset, targets, held);

        if (i == 0) {
            // The motion starts where the robot has converged on the first frame's targets, not
            // at its starting posture: reaching the first pose is the controller's slow approach
            // before it plays a trajectory (hrpsys's goto). The approach is solved as up to 2 s
            // of frames on the first targets with the usual velocity budget, so it stays a
            // continuous path from the starting posture (one big unbounded step can land in a
            // twisted solution); it is not part of the output.
            //
            // During the approach the CoM and the head position follow the robot instead of
            // leading it: the first pose (the arms where the performer holds them) moves the
            // robot's CoM, and a CoM held where the starting posture had it would have to be
            // paid for by the levels below (HRP-2: 10 DoF between waist and head for 11 rows of
            // CoM, head position and orientations, so the head pitched 19 deg down on a standing
            // trial). The CoM anticipation then starts from the first pose's CoM and the head
            // target from its head (align_head), so the first frame's targets are consistent.
            Eigen::VectorXd before = q;
            solver.free_com_and_head(options.align_head);
            for (int k = 0; k < int(2.0 / dt); ++k) {
                before = q;
                // Each approach frame settles (no early stop on a crawling level) and the approach
                // ends when a frame no longer moves: then q is the first frame's fixed point.
                solver.solve(targets, dt, q, 0, true);
                if ((q - before).cwiseAbs().maxCoeff() < 1e-6) break;
            }
            solver.free_com_and_head(false);
            solver.reset_velocity();
            const FrameTargets robot = robot_features(s, solver.data());
            com = balance::ComAnticipation(options.com, robot.com, sole_centre(s, 0), sole_centre(s, 4));
            targets.com = com.step(targets.stance, head_velocity, dt);
            if (options.align_head) {
                offset += robot.head_position - targets.head_position;
                targets.head_position = robot.head_position;
            }
        }
        q_previous = q;
        const auto t0 = Clock::now();
        const FrameSolveStats stats = solver.solve(targets, dt, q);
        out.ik_us[i] = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
        if (!q.allFinite()) {
            // Never a NaN in the output: keep the previous posture (counted; should not happen).
            q = q_previous;
            solver.update(q);
            ++m.non_finite_frames;
        }
        iterations += stats.iterations;
        out.iterations[i] = stats.iterations;
        m.iterations_max = std::max(m.iterations_max, stats.iterations);
        if (stats.iterations >= options.ik.max_iterations) ++m.frames_at_iteration_cap;
        if (!stats.converged) ++m.frames_not_converged;

        out.q.col(Eigen::Index(i)) = q;
        out.targets[i] = targets;
        out.robot[i] = robot_features(s, solver.data());
        const auto& d = solver.data();
        const double left_d = (targets.left_wrist.p - d.oMi[std::size_t(s.left_arm.shoulder_body)].p).norm();
        const double right_d = (targets.right_wrist.p - d.oMi[std::size_t(s.right_arm.shoulder_body)].p).norm();
        out.left_beyond_length[i] = left_d > s.left_arm.length_m;
        out.right_beyond_length[i] = right_d > s.right_arm.length_m;
        // Reachable: the solution is there already, or the arm alone gets there (the check runs
        // only on the frames the solution misses by more than its tolerance).
        auto reachable = [&](ArmReachCheck& check, const Eigen::Vector3d& target, const Eigen::Vector3d& reached) {
            return (target - reached).norm() <= check.tolerance_m || check.residual(d, q, target) <= check.tolerance_m;
        };
        out.left_reachable[i] = reachable(left_reach, targets.left_wrist.p, out.robot[i].left_wrist.p);
        out.right_reachable[i] = reachable(right_reach, targets.right_wrist.p, out.robot[i].right_wrist.p);
        auto in_range = [&](DirectionReachCheck& check, TargetKind kind, const Eigen::Vector3d& target,
                            const Eigen::Vector3d& reached) {
            return direction_deg(s, kind, target, reached) * std::numbers::pi / 180.0 <= check.tolerance_rad ||
                   check.residual(d, q, target) <= check.tolerance_rad;
        };
        out.chest_in_range[i] = in_range(chest_reach, TargetKind::chest, targets.chest, out.robot[i].chest);
        out.head_in_range[i] = in_range(head_reach, TargetKind::head, targets.head, out.robot[i].head);
    }
    m.iterations_mean = iterations / double(n);
    report_acceleration_bound(s, options.ik, m);
    m.held_head_position = held.head_position, m.held_left_wrist = held.left_wrist, m.held_right_wrist = held.right_wrist;
    m.held_chest = held.chest, m.held_waist = held.waist, m.held_head = held.head;
    return out;
}

RobotMotion to_motion(const RobotSetup& s, const Eigen::MatrixXd& q, double rate_hz) {
    RobotMotion motion;
    motion.robot = s.model.name;
    motion.rate_hz = rate_hz;
    for (const auto& j : s.model.joints) motion.joint_names.push_back(j.name);
    motion.q = q;
    for (Eigen::Index i = 0; i < q.cols(); ++i) motion.times.push_back(double(i) / rate_hz);
    return motion;
}

nlohmann::json provenance(const std::string& input, const RobotSetup& s, const RetargetOptions& o, const HumanTake& human) {
    return {{"input", input},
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

}  // namespace

RetargetSummary retarget_take(const std::string& input, const RobotSetup& setup, const RetargetOptions& options,
                              const std::filesystem::path& out_dir) {
    const auto t_start = Clock::now();
    HumanOptions human_options = options.human;
    if (human_options.calibration.target_height_m <= 0) human_options.calibration.target_height_m = setup.map.height;
    const HumanTake human = build_human_take(read_marker_file(input), human_options);
    check_transferable(human, input);
    const double rate = human.markers.rate_hz();

    RetargetSummary summary;
    eval::RetargetMetrics& m = summary.metrics;
    m.robot = setup.model.name;
    m.input = input;
    m.frames = int(human.hn.size());
    m.rate_hz = rate;
    m.duration_s = double(human.hn.size() - 1) / rate;
    m.human_seconds = seconds_since(t_start);

    const auto t_ik = Clock::now();
    Solved solved = solve_take(human, setup, options, m);
    m.ik_seconds = seconds_since(t_ik);
    const auto t_eval = Clock::now();
    tracking_metrics(setup, solved, m);
    dynamics_metrics(setup, solved, 1.0 / rate, options, m);
    m.feet_fixed = eval::check_feet_fixed(human.hn, human.calibration.scale, rate, m.violations.frames_at_velocity_limit);
    m.evaluation_seconds = seconds_since(t_eval);
    m.ik_us_median = percentile(solved.ik_us, 0.5);
    m.ik_us_p99 = percentile(solved.ik_us, 0.99);
    m.frames_per_second = double(m.frames) / seconds_since(t_start);
    m.notes = human.notes;
    m.notes.insert(m.notes.end(), setup.notes.begin(), setup.notes.end());
    if (options.align_head) m.notes.push_back("head target aligned on the robot's head at the standing posture");

    const RobotMotion motion = to_motion(setup, solved.q, rate);
    write_motion_csv(motion, (out_dir / "motion.csv").string());
    write_motion_json(motion, provenance(input, setup, options, human), (out_dir / "motion.json").string());
    write_targets_csv(solved.targets, rate, (out_dir / "targets.csv").string());
    write_tracking_csv(setup, solved, rate, (out_dir / "tracking.csv").string());
    const nlohmann::json metrics = eval::metrics_to_json(m);
    write_file_atomically((out_dir / "metrics.json").string(), [&](std::ostream& o) { o << metrics.dump(2) << '\n'; });
    if (options.write_report) report::write_retarget_report(m, setup, (out_dir / "report.md").string());

    summary.frames = m.frames;
    summary.rate_hz = rate;
    summary.duration_s = m.duration_s;
    summary.notes = m.notes;
    return summary;
}

}  // namespace mimic::retarget
