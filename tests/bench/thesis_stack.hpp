#pragma once
// The thesis's 8-level stack on real kinematics (shared by bench_thesis_stack and its DART and
// KDL baselines): the robot, its tasks, moving reachable targets, one solver iteration, a
// converged frame, and the timing and reporting the three benches share.
#include <algorithm>
#include <cmath>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "src/core/source_paths.hpp"
#include "src/ik/prioritized_solver.hpp"
#include "src/ik/task_level.hpp"
#include "src/ik/tasks.hpp"
#include "src/robot/center_of_mass.hpp"
#include "src/robot/configuration.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/frame_jacobian.hpp"
#include "src/robot/robot_map.hpp"
#include "src/robot/robot_model.hpp"
#include "src/robot/urdf_summary.hpp"
#include "tests/test_support.hpp"

namespace mimic::bench {

using namespace mimic;
using namespace mimic::ik;
using robot::RobotData;
using robot::RobotModel;

struct Stack {
    RobotModel model;
    robot::RobotMap map;
    std::unique_ptr<RobotData> data;
    Eigen::VectorXd q0, qmin, qmax, vmax;
    std::unique_ptr<PoseTask> lfoot, rfoot, lwrist, rwrist;
    std::unique_ptr<ComGroundTask> com;
    std::unique_ptr<PositionTask> head;
    std::unique_ptr<OrientationVectorTask> chest, waist, head_dir;
    std::unique_ptr<PrioritizedProblem> problem;
    std::unique_ptr<PrioritizedSolver> solver;
    double dt = 1.0 / 120.0;
    int worst_level = -1;  // level of the largest error in the last iteration
    Eigen::VectorXd lo, hi, no_speed_limit;  // the frame's joint box; speed limits live in it
    Eigen::VectorXd frame_step;             // sum of the solver steps of the last frame
};

inline void update(Stack& s, const Eigen::VectorXd& q) {
    robot::forward_kinematics(s.model, *s.data, q);
    robot::compute_joint_jacobians(s.model, *s.data);
    robot::center_of_mass(s.model, *s.data);
}

inline std::unique_ptr<Stack> make_stack(const std::string& urdf, const robot::RobotMap& map) {
    auto s = std::make_unique<Stack>();
    s->model = robot::load_urdf_file(urdf);
    s->map = map;
    s->data = std::make_unique<RobotData>(s->model);
    s->q0 = robot::neutral_configuration(s->model);
    for (const auto& [name, angle] : map.posture) s->q0[s->model.joints[std::size_t(s->model.joint_index(name))].iq] = angle;
    const int nj = s->model.num_joints();
    s->qmin.resize(nj), s->qmax.resize(nj), s->vmax.resize(nj);
    for (int j = 0; j < nj; ++j) {
        const auto& jt = s->model.joints[std::size_t(j)];
        s->qmin[j] = jt.lower, s->qmax[j] = jt.upper, s->vmax[j] = jt.velocity > 0 ? jt.velocity : 5.0;
    }
    s->no_speed_limit = Eigen::VectorXd::Constant(nj, 1e9);
    s->frame_step = Eigen::VectorXd::Zero(s->model.nv);
    update(*s, s->q0);
    auto frame = [&](const std::string& link) { return s->model.frame_index(link); };
    const auto& M = s->model;
    const auto& D = *s->data;
    s->lfoot = std::make_unique<PoseTask>(M, frame(map.left_foot.link), D.oMf[std::size_t(frame(map.left_foot.link))]);
    s->rfoot = std::make_unique<PoseTask>(M, frame(map.right_foot.link), D.oMf[std::size_t(frame(map.right_foot.link))]);
    s->com = std::make_unique<ComGroundTask>(M);
    s->head = std::make_unique<PositionTask>(M, frame(map.head.link));
    s->lwrist = std::make_unique<PoseTask>(M, frame(map.left_wrist.link));
    s->rwrist = std::make_unique<PoseTask>(M, frame(map.right_wrist.link));
    const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
    // Two rows each (the plane orthogonal to the target): the same least-squares problem as the
    // three world rows, full rank (tests/ik_orientation_rows_test.cpp).
    const auto plane = OrientationVectorRows::target_plane;
    s->chest = std::make_unique<OrientationVectorTask>(M, frame(map.chest.link), map.chest.forward, x, plane);
    s->waist = std::make_unique<OrientationVectorTask>(M, frame(map.waist.link), map.waist.forward, x, plane);
    s->head_dir = std::make_unique<OrientationVectorTask>(M, frame(map.head.link), map.head.forward, x, plane);
    s->problem = std::make_unique<PrioritizedProblem>(M.nv, 64, 8);
    // Damping only below sigma = 0.005 (lambda_max 0.002, one level's gain <= 273): the stack's
    // targets are reachable, and with the default 0.05 / 0.02 the errors of the lower levels
    // crawl (0.5 % per iteration) along projected directions with sigma ~ 1e-3.
    s->solver = std::make_unique<PrioritizedSolver>(M.nv, 64, 8, SolverSettings{0.005, 0.002});
    return s;
}

// Targets of frame k: the feature values of the reference posture q0 + sinusoids (arms, chest,
// head, legs), feet kept at their start.
inline void set_targets(Stack& s, int k) {
    Eigen::VectorXd q = s.q0;
    const double t = k * s.dt;
    for (int j = 0; j < s.model.num_joints(); ++j) {
        const auto& jt = s.model.joints[std::size_t(j)];
        // Legs stay put, so the feet of the reference posture are where the feet tasks hold them
        // and every target is reachable at once.
        bool leg = false;
        for (const char* w : {"LEG", "leg", "hip", "knee", "ankle"}) leg = leg || jt.name.find(w) != std::string::npos;
        if (leg) continue;
        const double mid = std::clamp(q[jt.iq], jt.lower, jt.upper);
        const double amp = 0.15 * std::min(1.0, (jt.upper - jt.lower) / 2.0);
        // Starts at the posture (frame 0 = q0): a first frame 0.14 rad away would be out of
        // reach of HRP-2's velocity limits (4 rad/s, 0.033 rad per frame) for a dozen frames.
        const double phase = 0.7 * j;
        q[jt.iq] = std::clamp(mid + amp * (std::sin(0.9 * t + phase) - std::sin(phase)), jt.lower, jt.upper);
    }
    update(s, q);
    const auto& D = *s.data;
    s.com->target = D.com.head<2>();
    s.head->target = D.oMf[std::size_t(s.head->frame)].p;
    s.lwrist->target = D.oMf[std::size_t(s.lwrist->frame)];
    s.rwrist->target = D.oMf[std::size_t(s.rwrist->frame)];
    s.chest->target = D.oMf[std::size_t(s.chest->frame)].R * s.chest->axis;
    s.waist->target = D.oMf[std::size_t(s.waist->frame)].R * s.waist->axis;
    s.head_dir->target = D.oMf[std::size_t(s.head_dir->frame)].R * s.head_dir->axis;
}

// Joint bounds of one frame: the position limits intersected with what the velocity limits allow
// from the frame's start; the iterations of a frame share that budget.
inline void frame_bounds(Stack& s, const Eigen::VectorXd& q_start, Eigen::VectorXd& lo, Eigen::VectorXd& hi) {
    const auto qj = q_start.tail(s.model.num_joints());
    lo = s.qmin.cwiseMax(qj - s.vmax * s.dt);
    hi = s.qmax.cwiseMin(qj + s.vmax * s.dt);
}

// Kinematics at q and the 8 levels filled; returns the largest task error (m or rad).
inline double fill_stack(Stack& s, const Eigen::VectorXd& q) {
    update(s, q);
    PrioritizedProblem& p = *s.problem;
    p.clear();
    const int feet = p.add_level(12);
    s.lfoot->fill(s.model, *s.data, q, p, feet, 0);
    s.rfoot->fill(s.model, *s.data, q, p, feet, 6);
    s.com->fill(s.model, *s.data, q, p, p.add_level(2));
    s.head->fill(s.model, *s.data, q, p, p.add_level(3));
    s.lwrist->fill(s.model, *s.data, q, p, p.add_level(6));
    s.rwrist->fill(s.model, *s.data, q, p, p.add_level(6));
    for (OrientationVectorTask* t : {s.chest.get(), s.waist.get(), s.head_dir.get()})
        t->fill(s.model, *s.data, q, p, p.add_level(t->dimension()));
    double worst = 0.0;
    for (int l = 0; l < p.n_levels(); ++l) {
        const double e = p.target(l).cwiseAbs().maxCoeff();  // gains are 1: the task errors
        if (e > worst) worst = e, s.worst_level = l;
    }
    return worst;
}

// Bounds (the frame's joint box seen from q), solve, integrate q.
inline void solve_and_step(Stack& s, Eigen::VectorXd& q, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
    PrioritizedProblem& p = *s.problem;
    set_step_bounds(p, q.tail(s.model.num_joints()), lo, hi, s.no_speed_limit, 1.0);
    s.solver->solve(p);
    robot::integrate(s.model, q, s.solver->step(), q);
    s.frame_step += s.solver->step();
}

// One iteration at q: kinematics, fill the 8 levels, bounds, solve, integrate. Returns the largest
// task error before the step.
inline double iterate(Stack& s, Eigen::VectorXd& q, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
    const double worst = fill_stack(s, q);
    solve_and_step(s, q, lo, hi);
    return worst;
}

struct FrameResult {
    int iterations = 0;   // solver calls
    double error = 0.0;   // largest task error at the returned q
};

// One frame to convergence from q (the previous frame's solution). Stops when the largest error
// is below 1e-6, or when below 1e-4 an iteration removed less than half of it: a gain-1 Newton
// step on reachable targets converges quadratically, so a linear crawl means the rest of the error
// lies in directions the damping holds back (sigma << epsilon), which more iterations only creep
// along. predict: start from q plus the previous frame's motion (targets move smoothly).
// fill: fills the problem at q and returns the error the stopping rule reads (fill_stack for
// the 8 levels; the DART comparison passes its four-level subset).
template <class Fill>
FrameResult solve_frame_with(Stack& s, Eigen::VectorXd& q, bool predict, Fill fill, int max_iterations = 20) {
    Eigen::VectorXd& lo = s.lo;
    Eigen::VectorXd& hi = s.hi;
    frame_bounds(s, q, lo, hi);
    if (predict) {
        robot::integrate(s.model, q, s.frame_step, q);
        auto qj = q.tail(s.model.num_joints());
        qj = qj.cwiseMax(lo).cwiseMin(hi);
    }
    s.frame_step.setZero();
    FrameResult r;
    double previous = 0.0;
    for (;;) {
        r.error = fill(s, q);
        if (r.error < 1e-6 || r.iterations >= max_iterations) break;
        if (r.iterations > 0 && r.error < 1e-4 && r.error > 0.5 * previous) break;
        previous = r.error;
        solve_and_step(s, q, lo, hi);
        ++r.iterations;
    }
    return r;
}

inline FrameResult solve_frame(Stack& s, Eigen::VectorXd& q, bool predict, int max_iterations = 20) {
    return solve_frame_with(s, q, predict, fill_stack, max_iterations);
}

inline Stack* hrp2() {
    static std::unique_ptr<Stack> s = [] {
        return make_stack(samples_source_dir() + "/robots/hrp2.urdf", robot::builtin_robot_map("hrp2"));
    }();
    return s.get();
}

inline Stack* g1() {
    static std::unique_ptr<Stack> s = []() -> std::unique_ptr<Stack> {
        const std::string urdf = test::data_file("robots/unitree_g1/g1_29dof_rev_1_0.urdf");
        if (urdf.empty()) return nullptr;
        robot::RobotMap map = robot::read_robot_map(samples_source_dir() + "/robots/g1.map.json");
        return make_stack(urdf, map);
    }();
    return s.get();
}

// Thread CPU time: the machine is shared, wall time counts the other jobs too.
inline double thread_cpu_us() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return 1e6 * double(t.tv_sec) + 1e-3 * double(t.tv_nsec);
}

// Largest error of a pose against its target: position (m) and, with_rotation, angle (rad).
inline double pose_error(const robot::SE3& m, const robot::SE3& target, bool with_rotation = true) {
    double e = (target.p - m.p).norm();
    if (with_rotation) e = std::max(e, log_so3(target.R * m.R.transpose()).norm());
    return e;
}

// Benchmarks take the robot as their first argument: 0 hrp2, 1 G1.
inline Stack* stack_of(const benchmark::State& state) { return state.range(0) == 0 ? hrp2() : g1(); }
inline std::string urdf_of(const benchmark::State& state) {
    return state.range(0) == 0 ? samples_source_dir() + "/robots/hrp2.urdf"
                               : test::data_file("robots/unitree_g1/g1_29dof_rev_1_0.urdf");
}

// Median and p99 of per-frame CPU times, iterations per frame (if >= 0), worst final error.
inline void report_frames(benchmark::State& state, std::vector<double>& cpu, double iterations, double worst) {
    std::sort(cpu.begin(), cpu.end());
    state.counters["median_us"] = cpu[cpu.size() / 2];
    state.counters["p99_us"] = cpu[std::min(cpu.size() - 1, cpu.size() * 99 / 100)];
    if (iterations >= 0) state.counters["iterations"] = iterations / double(cpu.size());
    state.counters["worst_final_error"] = worst;
}

}  // namespace mimic::bench
