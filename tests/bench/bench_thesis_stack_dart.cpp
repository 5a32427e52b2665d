// Baseline for bench_thesis_stack: DART 6.12's HierarchicalIK (WholeBodyIK, gradient descent on
// the levels' errors, lower gradients projected into the higher null spaces; dart/dynamics/
// HierarchicalIK.hpp) against mimic's PrioritizedSolver on the same robot, the same targets and
// the same four-level stack:
//   1 both feet 6D, 2 head position, 3 left wrist 6D, 4 right wrist 6D
// (DART's stack cannot express the thesis's CoM ground projection or orientation-vector tasks
// directly, so both solve this subset; the full 8-level stack is in bench_thesis_stack).
// The URDF is loaded by dart::utils::DartLoader (floating base, joint position limits as the
// problem's bounds). Both solvers are warm-started from the previous frame; DART runs at most 200
// gradient-descent iterations per frame, mimic its stopping rule (thesis_stack.hpp).
// Differences: DART has no velocity limits (mimic's frames keep them) and weights the levels'
// gradients instead of solving each level exactly in the null space of the ones above.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include <benchmark/benchmark.h>
// Not dart/dart.hpp: it includes IkFast.hpp, whose ikfast.h Debian's libdart-dev does not ship.
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/FreeJoint.hpp>
#include <dart/dynamics/HierarchicalIK.hpp>
#include <dart/dynamics/InverseKinematics.hpp>
#include <dart/dynamics/SimpleFrame.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/optimizer/Solver.hpp>
#include <dart/utils/urdf/DartLoader.hpp>

#include "tests/bench/thesis_stack.hpp"

namespace {

using namespace mimic::bench;

// The four targets of frame k, from the stack's moving reference posture.
struct Targets {
    mimic::robot::SE3 lfoot, rfoot, head, lwrist, rwrist;
};
Targets targets_of(Stack& s, int k) {
    set_targets(s, k);
    Targets t;
    t.lfoot = s.lfoot->target;
    t.rfoot = s.rfoot->target;
    t.head.p = s.head->target;
    t.lwrist = s.lwrist->target;
    t.rwrist = s.rwrist->target;
    return t;
}

// mimic's four-level stack at q; returns the largest error (same measure as DART's below).
double fill_four_levels(Stack& s, const Eigen::VectorXd& q) {
    update(s, q);
    PrioritizedProblem& p = *s.problem;
    p.clear();
    const int feet = p.add_level(12);
    s.lfoot->fill(s.model, *s.data, q, p, feet, 0);
    s.rfoot->fill(s.model, *s.data, q, p, feet, 6);
    s.head->fill(s.model, *s.data, q, p, p.add_level(3));
    s.lwrist->fill(s.model, *s.data, q, p, p.add_level(6));
    s.rwrist->fill(s.model, *s.data, q, p, p.add_level(6));
    const auto& d = *s.data;
    auto at = [&](int frame) { return d.oMf[std::size_t(frame)]; };
    const auto lf = at(s.lfoot->frame), rf = at(s.rfoot->frame);
    const auto lw = at(s.lwrist->frame), rw = at(s.rwrist->frame);
    const auto hd = at(s.head->frame);
    mimic::robot::SE3 head_target;
    head_target.p = s.head->target;
    return std::max({pose_error(lf, s.lfoot->target), pose_error(rf, s.rfoot->target),
                     pose_error(hd, head_target, false), pose_error(lw, s.lwrist->target),
                     pose_error(rw, s.rwrist->target)});
}

struct DartStack {
    dart::dynamics::SkeletonPtr skel;
    dart::dynamics::BodyNode *lfoot = nullptr, *rfoot = nullptr, *head = nullptr, *lwrist = nullptr,
                            *rwrist = nullptr;
    dart::dynamics::SimpleFramePtr t_lfoot, t_rfoot, t_head, t_lwrist, t_rwrist;
};

Eigen::Isometry3d iso(const mimic::robot::SE3& m) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = m.R;
    t.translation() = m.p;
    return t;
}

// Puts mimic's configuration q (base x y z, qw qx qy qz, joints) on the DART skeleton.
void set_dart_positions(const Stack& s, DartStack& d, const Eigen::VectorXd& q) {
    const auto base = mimic::robot::base_placement(q);
    auto* root = dynamic_cast<dart::dynamics::FreeJoint*>(d.skel->getRootJoint());
    root->setPositions(dart::dynamics::FreeJoint::convertToPositions(iso(base)));
    for (const auto& jt : s.model.joints) {
        if (jt.iq <= 0) continue;
        if (auto* j = d.skel->getJoint(jt.name)) j->setPosition(0, q[jt.iq]);
    }
}

std::unique_ptr<DartStack> make_dart(Stack& s, const std::string& urdf) {
    auto d = std::make_unique<DartStack>();
    dart::utils::DartLoader loader;
    d->skel = loader.parseSkeleton(dart::common::Uri::createFromPath(urdf));
    if (!d->skel) return nullptr;
    set_dart_positions(s, *d, s.q0);
    auto node = [&](int frame) { return d->skel->getBodyNode(s.model.frames[std::size_t(frame)].name); };
    d->lfoot = node(s.lfoot->frame);
    d->rfoot = node(s.rfoot->frame);
    d->head = node(s.head->frame);
    d->lwrist = node(s.lwrist->frame);
    d->rwrist = node(s.rwrist->frame);
    if (!d->lfoot || !d->rfoot || !d->head || !d->lwrist || !d->rwrist) return nullptr;
    auto add = [](dart::dynamics::BodyNode* bn, std::size_t level, bool position_only) {
        auto target = dart::dynamics::SimpleFrame::createShared(dart::dynamics::Frame::World(), bn->getName() + "_target");
        auto ik = bn->getIK(true);
        ik->setTarget(target);
        ik->useWholeBody();
        ik->setHierarchyLevel(level);
        if (position_only) {
            const double inf = std::numeric_limits<double>::infinity();
            ik->getErrorMethod().setAngularBounds(Eigen::Vector3d::Constant(-inf), Eigen::Vector3d::Constant(inf));
        }
        return target;
    };
    d->t_lfoot = add(d->lfoot, 0, false);
    d->t_rfoot = add(d->rfoot, 0, false);
    d->t_head = add(d->head, 1, true);
    d->t_lwrist = add(d->lwrist, 2, false);
    d->t_rwrist = add(d->rwrist, 3, false);
    auto wb = d->skel->getIK(true);
    wb->getSolver()->setNumMaxIterations(200);
    return d;
}

double dart_error(const DartStack& d, const Targets& t) {
    auto err = [](const dart::dynamics::BodyNode* bn, const mimic::robot::SE3& target, bool rot) {
        const Eigen::Isometry3d& w = bn->getWorldTransform();
        mimic::robot::SE3 m;
        m.R = w.linear();
        m.p = w.translation();
        return pose_error(m, target, rot);
    };
    return std::max({err(d.lfoot, t.lfoot, true), err(d.rfoot, t.rfoot, true), err(d.head, t.head, false),
                     err(d.lwrist, t.lwrist, true), err(d.rwrist, t.rwrist, true)});
}

// DART's kinematics for the thesis stack, the counterpart of bench_thesis_stack's
// BM_KinematicsForTheStack: set the configuration, then the world Jacobians of the 7 task bodies
// (feet, head, wrists, chest, waist) and the CoM Jacobian (DART computes them lazily on request).
void BM_DartKinematicsForTheStack(benchmark::State& state) {
    Stack* s = stack_of(state);
    if (!s) return state.SkipWithError("robot data missing");
    auto d = make_dart(*s, urdf_of(state));
    if (!d) return state.SkipWithError("DART could not load the robot or find its links");
    set_dart_positions(*s, *d, s->q0);
    const Eigen::VectorXd q0 = d->skel->getPositions();
    Eigen::VectorXd q1 = q0;
    q1.tail(q1.size() - 6).array() += 1e-3;  // two configurations, so no cached result is reused
    std::vector<dart::dynamics::BodyNode*> bodies = {d->lfoot, d->rfoot, d->head, d->lwrist, d->rwrist};
    for (int frame : {s->chest->frame, s->waist->frame})
        if (auto* bn = d->skel->getBodyNode(s->model.frames[std::size_t(frame)].name)) bodies.push_back(bn);
    if (bodies.size() != 7) return state.SkipWithError("DART: chest or waist link missing");
    bool flip = false;
    for (auto _ : state) {
        d->skel->setPositions((flip = !flip) ? q1 : q0);
        for (auto* bn : bodies) benchmark::DoNotOptimize(bn->getWorldJacobian().data());
        benchmark::DoNotOptimize(d->skel->getCOMLinearJacobian().data());
    }
}

// DART's WholeBodyIK on the four-level stack, frames of thesis_stack.hpp's moving targets.
void BM_DartHierarchicalIK(benchmark::State& state) {
    Stack* s = stack_of(state);
    if (!s) return state.SkipWithError("robot data missing");
    auto d = make_dart(*s, urdf_of(state));
    if (!d) return state.SkipWithError("DART could not load the robot or find its links");
    auto wb = d->skel->getIK(true);
    std::vector<double> cpu;
    double worst = 0.0;
    int k = 0;
    for (auto _ : state) {
        state.PauseTiming();
        const Targets t = targets_of(*s, k++);
        d->t_lfoot->setTransform(iso(t.lfoot));
        d->t_rfoot->setTransform(iso(t.rfoot));
        d->t_head->setTransform(iso(t.head));
        d->t_lwrist->setTransform(iso(t.lwrist));
        d->t_rwrist->setTransform(iso(t.rwrist));
        state.ResumeTiming();
        const double c0 = thread_cpu_us();
        wb->solveAndApply(true);
        cpu.push_back(thread_cpu_us() - c0);
        worst = std::max(worst, dart_error(*d, t));
    }
    report_frames(state, cpu, 200.0 * double(cpu.size()), worst);
    state.counters["iterations"] = double(wb->getSolver()->getNumMaxIterations());
}

// mimic's PrioritizedSolver on the same four levels and frames (velocity limits kept).
void BM_MimicFourLevels(benchmark::State& state) {
    Stack* s = stack_of(state);
    if (!s) return state.SkipWithError("robot data missing");
    Eigen::VectorXd q = s->q0;
    s->frame_step.setZero();
    std::vector<double> cpu;
    double worst = 0.0, iterations = 0.0;
    int k = 0;
    for (auto _ : state) {
        state.PauseTiming();
        set_targets(*s, k++);
        state.ResumeTiming();
        const double c0 = thread_cpu_us();
        const FrameResult r = solve_frame_with(*s, q, true, fill_four_levels);  // its stopping rule
        cpu.push_back(thread_cpu_us() - c0);
        iterations += r.iterations;
        worst = std::max(worst, r.error);
    }
    report_frames(state, cpu, iterations, worst);
}

BENCHMARK(BM_DartKinematicsForTheStack)->Arg(0)->Arg(1)->ArgName("hrp2_0_g1_1");
BENCHMARK(BM_DartHierarchicalIK)->Arg(0)->Arg(1)->ArgName("hrp2_0_g1_1")->Iterations(60)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MimicFourLevels)->Arg(0)->Arg(1)->ArgName("hrp2_0_g1_1")->Iterations(60);

}  // namespace

BENCHMARK_MAIN();
