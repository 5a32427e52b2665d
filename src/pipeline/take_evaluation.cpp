#include "src/pipeline/take_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "formats/atomic_file.hpp"
#include "src/balance/multibody_zmp.hpp"
#include "src/balance/support_polygon.hpp"
#include "src/eval/finite_differences.hpp"
#include "src/robot/forward_kinematics.hpp"

namespace mimic::pipeline {

void write_tracking_csv(const retarget::RobotSetup& s, const retarget::SolvedTake& solved, const std::string& path) {
    const double rate_hz = solved.rate_hz;
    write_file_atomically(path, [&](std::ostream& out) {
        out.imbue(std::locale::classic());
        out.precision(6);
        out << "time,stance,com_error_m,head_error_m,left_wrist_error_m,right_wrist_error_m,left_wrist_deg,"
               "right_wrist_deg,chest_deg,waist_deg,head_deg,iterations,left_reachable,right_reachable,zmp_x,zmp_y,"
               "zmp_margin_m\n";
        for (std::size_t i = 0; i < solved.targets.size(); ++i) {
            const retarget::FrameTargets& t = solved.targets[i];
            const retarget::FrameTargets& r = solved.achieved[i];
            out << double(i) / rate_hz << ',' << balance::stance_name(t.stance) << ',' << (t.com - r.com).norm() << ','
                << (t.head_position - r.head_position).norm() << ',' << (t.left_wrist.p - r.left_wrist.p).norm() << ','
                << (t.right_wrist.p - r.right_wrist.p).norm() << ','
                << eval::rotation_angle_deg(t.left_wrist.R, r.left_wrist.R) << ','
                << eval::rotation_angle_deg(t.right_wrist.R, r.right_wrist.R) << ','
                << retarget::direction_error_deg(s, retarget::TargetKind::chest, t.chest, r.chest) << ','
                << retarget::direction_error_deg(s, retarget::TargetKind::waist, t.waist, r.waist) << ','
                << retarget::direction_error_deg(s, retarget::TargetKind::head, t.head, r.head) << ',' << solved.iterations[i] << ','
                << int(solved.left_reachable[i]) << ',' << int(solved.right_reachable[i]) << ',';
            if (std::isnan(solved.zmp_margin[i])) out << ",,\n";
            else out << solved.zmp[i].x() << ',' << solved.zmp[i].y() << ',' << solved.zmp_margin[i] << '\n';
        }
    });
}

namespace {

// The p-quantile (0..1) of v, 0 when empty.
double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, std::size_t(p * double(v.size())))];
}

void add_wrist(eval::WristMetrics& w, const robot::SE3& target, const robot::SE3& robot, const robot::WristElement& map,
               bool reachable, bool beyond_length, double& worst) {
    const Eigen::Vector3d e = target.p - robot.p;
    w.beyond_arm_length_frames += beyond_length;
    w.position.add(e);
    (reachable ? w.reachable : w.unreachable).add(e);
    w.arm_normal.add(target.R * map.arm_normal, robot.R * map.arm_normal);
    w.orientation_deg.add(eval::rotation_angle_deg(target.R, robot.R));
    worst = std::max(worst, e.norm());
}

void tracking_metrics(const retarget::RobotSetup& s, const retarget::SolvedTake& solved, eval::RetargetMetrics& m) {
    for (std::size_t i = 0; i < solved.targets.size(); ++i) {
        const retarget::FrameTargets& t = solved.targets[i];
        const retarget::FrameTargets& r = solved.achieved[i];
        const Eigen::Vector2d ec = t.com - r.com;
        m.com.add(Eigen::Vector3d(ec.x(), ec.y(), 0.0));
        m.worst_com_m = std::max(m.worst_com_m, ec.norm());
        m.head_position.add(t.head_position - r.head_position);
        m.worst_head_m = std::max(m.worst_head_m, (t.head_position - r.head_position).norm());
        add_wrist(m.left_wrist, t.left_wrist, r.left_wrist, s.map.left_wrist, solved.left_reachable[i],
                  solved.left_beyond_length[i], m.worst_left_wrist_m);
        add_wrist(m.right_wrist, t.right_wrist, r.right_wrist, s.map.right_wrist, solved.right_reachable[i],
                  solved.right_beyond_length[i], m.worst_right_wrist_m);
        m.head.add(t.head, r.head, s.stack.heading(retarget::TargetKind::head));
        m.chest.add(t.chest, r.chest, s.stack.heading(retarget::TargetKind::chest));
        if (solved.head_in_range[i]) m.head_in_range.add(t.head, r.head, s.stack.heading(retarget::TargetKind::head));
        if (solved.chest_in_range[i]) m.chest_in_range.add(t.chest, r.chest, s.stack.heading(retarget::TargetKind::chest));
        m.waist.add(t.waist, r.waist, s.stack.heading(retarget::TargetKind::waist));
        m.worst_head_deg = std::max(m.worst_head_deg, retarget::direction_error_deg(s, retarget::TargetKind::head, t.head, r.head));
        m.worst_chest_deg = std::max(m.worst_chest_deg, retarget::direction_error_deg(s, retarget::TargetKind::chest, t.chest, r.chest));
        m.worst_waist_deg = std::max(m.worst_waist_deg, retarget::direction_error_deg(s, retarget::TargetKind::waist, t.waist, r.waist));
        if (t.stance == balance::Stance::double_support) ++m.double_support_frames;
        else ++m.single_support_frames;
    }
    m.left_wrist.arm_length_m = s.left_arm.length_m;
    m.right_wrist.arm_length_m = s.right_arm.length_m;
}

// Why self-collisions cannot be counted for this run ("" when they can): a robot without usable
// collision geometry reports that, not 0 collisions.
std::string self_collision_unchecked_reason(const retarget::RobotSetup& s, const EvaluationOptions& options) {
    if (!options.check_self_collisions) return "turned off (check_self_collisions)";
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
eval::MotionSmoothness smoothness(const retarget::RobotSetup& s, const retarget::SolvedTake& solved, double dt) {
    const Eigen::Index n = solved.q.cols();
    Eigen::MatrixXd targets(11, n), achieved(11, n);
    auto stack = [](const retarget::FrameTargets& f, Eigen::Ref<Eigen::VectorXd> out) {
        out << f.com, f.head_position, f.left_wrist.p, f.right_wrist.p;
    };
    for (Eigen::Index i = 0; i < n; ++i) {
        stack(solved.targets[std::size_t(i)], targets.col(i));
        stack(solved.achieved[std::size_t(i)], achieved.col(i));
    }
    const int nj = s.model.num_joints();
    eval::MotionSmoothness out = eval::measure_smoothness(solved.q.bottomRows(nj), s.v_max, dt, targets, achieved);
    for (eval::JointSmoothness& j : out.joints) j.name = s.model.joints[std::size_t(j.joint)].name;
    return out;
}

void dynamics_metrics(const retarget::RobotSetup& s, retarget::SolvedTake& solved, double dt, const EvaluationOptions& options,
                      eval::RetargetMetrics& m) {
    const int nj = s.model.num_joints();
    m.violations = eval::count_limit_violations(solved.q.bottomRows(nj), s.q_min, s.q_max, s.v_max, dt);
    m.smoothness = smoothness(s, solved, dt);
    Eigen::MatrixXd v, a;
    eval::differentiate_motion(s.model, solved.q, dt, v, a);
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
        const bool defined = balance::multibody_zmp(s.model, data, solved.q.col(i), v.col(i), a.col(i), zmp, &normal_force);
        if (!defined || normal_force < min_normal_force) {
            ++m.zmp_unloaded_frames;
            continue;
        }
        ++m.zmp_frames;
        const double margin = balance::signed_distance_to_polygon(solved.plan.frames[std::size_t(i)].support, zmp);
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
void report_acceleration_bound(const retarget::RobotSetup& s, const retarget::FrameSolverOptions& ik, eval::RetargetMetrics& m) {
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

// The soles the robot achieved against the plan's contacts (metrics.json "feet"): per foot, each
// run of contact frames is a stance; its sole centre must not move horizontally (slide), its sole
// must lie on the floor (float above, penetration below, from the corners' heights), and the frame
// before a landing (contact after a swing) gives the landing speed.
void feet_metrics(const retarget::RobotSetup& s, const retarget::SolvedTake& solved, eval::RetargetMetrics& m) {
    const std::size_t n = solved.achieved.size();
    if (n == 0 || solved.plan.frames.size() < n) return;
    eval::FeetMetrics& f = m.feet;
    for (const bool left : {true, false}) {
        const balance::SoleShape& sole = left ? s.left_sole : s.right_sole;
        Eigen::Vector2d stance_start = Eigen::Vector2d::Zero();
        Eigen::Vector3d last_centre = Eigen::Vector3d::Zero();
        for (std::size_t i = 0; i < n; ++i) {
            const robot::SE3& foot = left ? solved.achieved[i].left_foot : solved.achieved[i].right_foot;
            const balance::PlanFrame& p = solved.plan.frames[i];
            const bool contact = left ? p.left_contact : p.right_contact;
            const bool was_contact = i > 0 && (left ? solved.plan.frames[i - 1].left_contact : solved.plan.frames[i - 1].right_contact);
            const Eigen::Vector3d centre = foot.act(sole.center);
            double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
            for (const Eigen::Vector3d& c : sole.corners) {
                const double z = foot.act(c).z();
                lowest = std::min(lowest, z), highest = std::max(highest, z);
            }
            f.penetration_max_m = std::max(f.penetration_max_m, -lowest);
            if (contact) {
                if (!was_contact) {
                    ++f.stances;
                    stance_start = centre.head<2>();
                    if (i > 0) {
                        ++f.landings;
                        f.landing_speed_max_m_s = std::max(f.landing_speed_max_m_s, (centre - last_centre).norm() * solved.rate_hz);
                    }
                }
                f.slide_max_m = std::max(f.slide_max_m, (centre.head<2>() - stance_start).norm());
                f.stance_float_max_m = std::max(f.stance_float_max_m, lowest);
            }
            last_centre = centre;
        }
    }
}

// The cart-table ZMP of the planned CoM against the plan's reference (REFERENCE section 6:
// p = c - (z_c / g) c'', c'' by central differences; the end frames use their neighbour's).
double zmp_reference_tracking_rms(const balance::BalancePlan& plan, double dt, double gravity) {
    const std::size_t n = plan.frames.size();
    if (n < 3 || plan.com_height_m <= 0) return 0.0;
    const double k = plan.com_height_m / gravity / (dt * dt);
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t c = std::clamp<std::size_t>(i, 1, n - 2);
        const Eigen::Vector2d acc_dt2 = plan.frames[c + 1].com - 2.0 * plan.frames[c].com + plan.frames[c - 1].com;
        const Eigen::Vector2d zmp = plan.frames[i].com - k * acc_dt2;
        sum += (zmp - plan.frames[i].zmp_reference).squaredNorm();
    }
    return std::sqrt(sum / double(n));
}

}  // namespace

void evaluate_solved_take(const retarget::RobotSetup& setup, retarget::SolvedTake& solved,
                          const retarget::FrameSolverOptions& ik, const EvaluationOptions& options, eval::RetargetMetrics& m) {
    const retarget::SolveCounts& c = solved.counts;
    m.iterations_mean = c.iterations_mean;
    m.iterations_max = c.iterations_max;
    m.frames_at_iteration_cap = c.frames_at_iteration_cap;
    m.frames_not_converged = c.frames_not_converged;
    m.non_finite_frames = c.non_finite_frames;
    m.held_head_position = c.held.head_position, m.held_left_wrist = c.held.left_wrist;
    m.held_right_wrist = c.held.right_wrist, m.held_chest = c.held.chest, m.held_waist = c.held.waist;
    m.held_head = c.held.head;
    report_acceleration_bound(setup, ik, m);
    tracking_metrics(setup, solved, m);
    dynamics_metrics(setup, solved, 1.0 / solved.rate_hz, options, m);
    feet_metrics(setup, solved, m);
    m.zmp_reference_tracking_rms_m = zmp_reference_tracking_rms(solved.plan, 1.0 / solved.rate_hz, setup.model.gravity.norm());
    m.stepping.mode = solved.plan.mode;
    m.stepping.steps = solved.plan.steps;
    m.stepping.footprints = solved.plan.footprints;
    m.stepping.footprints_adjusted = solved.plan.footprints_adjusted;
    m.ik_us_median = percentile(solved.ik_us, 0.5);
    m.ik_us_p99 = percentile(solved.ik_us, 0.99);
}

}  // namespace mimic::pipeline
