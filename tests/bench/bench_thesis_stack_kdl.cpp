// Second baseline for bench_thesis_stack: KDL's ChainIkSolverPos_NR_JL (Newton-Raphson on a
// chain with joint limits, pseudo-inverse velocity solver) on one wrist chain, root body -> right
// wrist (hrp2: chest 2 + arm 6 joints; G1: waist 3 + arm 7), against mimic's PrioritizedSolver on
// the same single 6D task with every other variable (floating base included) frozen. Targets: the
// right wrist of thesis_stack.hpp's moving reference posture, in the root body's frame; both
// warm-started from the previous frame, both to 1e-6 (KDL: twist norm; mimic: largest component)
// or 100 iterations, joint ranges only (no velocity limits: KDL has none).
#include <algorithm>
#include <vector>

#include <benchmark/benchmark.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treejnttojacsolver.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include "tests/bench/thesis_stack.hpp"

namespace {

using namespace mimic::bench;

// The right wrist target of frame k in the root body's frame (the reference keeps q0's base).
mimic::robot::SE3 wrist_target_in_root(Stack& s, int k) {
    set_targets(s, k);
    return mimic::robot::base_placement(s.q0).inverse() * s.rwrist->target;
}

struct KdlChain {
    KDL::Chain chain;
    std::vector<int> joints;  // mimic joint index of each chain joint
};

bool make_chain(const Stack& s, const std::string& urdf, KdlChain& c) {
    KDL::Tree tree;
    if (!kdl_parser::treeFromFile(urdf, tree)) return false;
    const std::string tip = s.model.frames[std::size_t(s.rwrist->frame)].name;
    if (!tree.getChain(s.model.bodies[0].name, tip, c.chain)) return false;
    for (const auto& seg : c.chain.segments)
        if (seg.getJoint().getType() != KDL::Joint::None) c.joints.push_back(s.model.joint_index(seg.getJoint().getName()));
    return true;
}

// KDL's kinematics for the thesis stack (the counterpart of bench_thesis_stack's
// BM_KinematicsForTheStack): TreeFkSolverPos_recursive and TreeJntToJacSolver for the 7 task
// frames (feet, head, wrists, chest, waist), one call per frame (its tree API). KDL has no CoM
// Jacobian and no floating base, so it does less work than mimic's update().
void BM_KdlKinematicsForTheStack(benchmark::State& state) {
    Stack* s = stack_of(state);
    if (!s) return state.SkipWithError("robot data missing");
    KDL::Tree tree;
    if (!kdl_parser::treeFromFile(urdf_of(state), tree)) return state.SkipWithError("KDL could not read the URDF");
    KDL::JntArray q(tree.getNrOfJoints());
    for (const auto& [name, element] : tree.getSegments()) {
        const KDL::Joint& joint = GetTreeElementSegment(element).getJoint();
        if (joint.getType() == KDL::Joint::None) continue;
        const int j = s->model.joint_index(joint.getName());
        if (j >= 0) q(GetTreeElementQNr(element)) = s->q0[s->model.joints[std::size_t(j)].iq];
    }
    std::vector<std::string> frames;
    for (int f : {s->lfoot->frame, s->rfoot->frame, s->head->frame, s->lwrist->frame, s->rwrist->frame,
                  s->chest->frame, s->waist->frame})
        frames.push_back(s->model.frames[std::size_t(f)].name);
    KDL::TreeFkSolverPos_recursive fk(tree);
    KDL::TreeJntToJacSolver jac(tree);
    KDL::Frame out;
    KDL::Jacobian J(tree.getNrOfJoints());
    for (auto _ : state) {
        for (const std::string& name : frames) {
            fk.JntToCart(q, out, name);
            jac.JntToJac(q, J, name);
        }
        benchmark::DoNotOptimize(J.data.data());
    }
}

void BM_KdlChainNrJl(benchmark::State& state) {
    Stack* s = stack_of(state);
    if (!s) return state.SkipWithError("robot data missing");
    KdlChain c;
    if (!make_chain(*s, urdf_of(state), c)) return state.SkipWithError("KDL could not build the chain");
    const unsigned n = c.chain.getNrOfJoints();
    KDL::JntArray qmin(n), qmax(n), q(n), out(n);
    for (unsigned i = 0; i < n; ++i) {
        const auto& jt = s->model.joints[std::size_t(c.joints[i])];
        qmin(i) = jt.lower, qmax(i) = jt.upper, q(i) = s->q0[jt.iq];
    }
    KDL::ChainFkSolverPos_recursive fk(c.chain);
    KDL::ChainIkSolverVel_pinv vel(c.chain);
    KDL::ChainIkSolverPos_NR_JL ik(c.chain, qmin, qmax, fk, vel, 100, 1e-6);
    std::vector<double> cpu;
    double worst = 0.0;
    int k = 0;
    for (auto _ : state) {
        state.PauseTiming();
        const mimic::robot::SE3 t = wrist_target_in_root(*s, k++);
        KDL::Frame target;
        for (int r = 0; r < 3; ++r) {
            target.p(r) = t.p[r];
            for (int col = 0; col < 3; ++col) target.M(r, col) = t.R(r, col);
        }
        state.ResumeTiming();
        const double c0 = thread_cpu_us();
        ik.CartToJnt(q, target, out);
        cpu.push_back(thread_cpu_us() - c0);
        q = out;
        KDL::Frame reached;
        fk.JntToCart(q, reached);
        mimic::robot::SE3 m;
        for (int r = 0; r < 3; ++r) {
            m.p[r] = reached.p(r);
            for (int col = 0; col < 3; ++col) m.R(r, col) = reached.M(r, col);
        }
        worst = std::max(worst, pose_error(m, t));
    }
    report_frames(state, cpu, -1.0, worst);
}

void BM_MimicOneWrist(benchmark::State& state) {
    Stack* s = stack_of(state);
    if (!s) return state.SkipWithError("robot data missing");
    KdlChain c;
    if (!make_chain(*s, urdf_of(state), c)) return state.SkipWithError("KDL could not build the chain");
    const int nj = s->model.num_joints();
    Eigen::VectorXd lo = Eigen::VectorXd::Zero(nj), hi = Eigen::VectorXd::Zero(nj);  // frozen...
    Eigen::VectorXd q = s->q0;
    PrioritizedProblem& p = *s->problem;
    PoseTask& wrist = *s->rwrist;
    std::vector<double> cpu;
    double worst = 0.0, iterations = 0.0;
    int k = 0;
    for (auto _ : state) {
        state.PauseTiming();
        set_targets(*s, k++);
        state.ResumeTiming();
        const double c0 = thread_cpu_us();
        double err = 0.0;
        int it = 0;
        for (;; ++it) {
            update(*s, q);
            p.clear();
            wrist.fill(s->model, *s->data, q, p, p.add_level(6));
            err = p.target(0).cwiseAbs().maxCoeff();
            if (err < 1e-6 || it >= 100) break;
            const auto qj = q.tail(nj);
            lo = qj, hi = qj;  // ... but the chain's joints, which get their range
            for (int j : c.joints) lo[j] = s->qmin[j], hi[j] = s->qmax[j];
            set_step_bounds(p, qj, lo, hi, s->no_speed_limit, 1.0);
            p.step_min().head(6).setZero();  // the base too
            p.step_max().head(6).setZero();
            s->solver->solve(p);
            robot::integrate(s->model, q, s->solver->step(), q);
        }
        cpu.push_back(thread_cpu_us() - c0);
        iterations += it;
        worst = std::max(worst, pose_error(s->data->oMf[std::size_t(wrist.frame)], wrist.target));
    }
    report_frames(state, cpu, iterations, worst);
}

BENCHMARK(BM_KdlKinematicsForTheStack)->Arg(0)->Arg(1)->ArgName("hrp2_0_g1_1");
BENCHMARK(BM_KdlChainNrJl)->Arg(0)->Arg(1)->ArgName("hrp2_0_g1_1")->Iterations(600);
BENCHMARK(BM_MimicOneWrist)->Arg(0)->Arg(1)->ArgName("hrp2_0_g1_1")->Iterations(600);

}  // namespace

BENCHMARK_MAIN();
