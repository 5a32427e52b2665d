// Self-collision check per frame on hrp2 (34 boxes and cylinders, 427 tested link pairs) and the
// Unitree G1 (21 mesh capsules, 3 mesh boxes, 8 spheres, 4 cylinders, 388 pairs): mimic's SelfCollisionChecker
// against DART 6.12's FCL detector in the same run, on the same 64 postures (random within the limits,
// blended with the reference posture so about half collide). Both answer yes/no over the same pairs
// (DART black-lists every pair mimic does not test); mimic also returns the deepest pair and its depth.
// DART runs its forward kinematics inside collide(), so compare BM_DartCollide with BM_MimicFkAndCheck.
// On G1 DART collides the real meshes (mimic: their capsules): same question, different shapes.
// BM_MimicDistances: CollisionDistance (5 cm activation) and every active pair's Jacobian row, on a
// path through the same postures (20 steps between two), as consecutive IK iterates see them.
// Run: build/dev/tests/bench_self_collision --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "src/collision/collision_distance.hpp"
#include "src/collision/self_collision.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/frame_jacobian.hpp"
#include "tests/test_support.hpp"
#if defined(MIMIC_HAVE_DART)
#include "tests/dart_self_collision.hpp"
#endif

namespace {

using namespace mimic;

struct Robot {
    std::string urdf;
    robot::RobotModel model;
    Eigen::VectorXd reference;
    std::vector<Eigen::VectorXd> postures;
};

Robot load(const std::string& name) {
    Robot r;
    r.urdf = name == "hrp2" ? test::source_dir() + "/samples/robots/hrp2.urdf"
                            : test::data_file("robots/unitree_g1/g1_29dof_rev_1_0.urdf");
    r.model = robot::load_urdf_file(r.urdf);
    r.reference = Eigen::VectorXd::Zero(r.model.nq);
    r.reference[3] = 1.0;
    if (name == "hrp2") {  // half sitting (samples/robots/hrp2.half_sitting.json), legs and arms
        for (const auto& [joint, value] : std::vector<std::pair<const char*, double>>{
                 {"RLEG_JOINT2", -0.453785606}, {"RLEG_JOINT3", 0.872664626}, {"RLEG_JOINT4", -0.41887902},
                 {"LLEG_JOINT2", -0.453785606}, {"LLEG_JOINT3", 0.872664626}, {"LLEG_JOINT4", -0.41887902},
                 {"CHEST_JOINT1", 0.034906585}, {"RARM_JOINT0", 0.261799388}, {"RARM_JOINT1", -0.174532925},
                 {"RARM_JOINT3", -0.523598776}, {"LARM_JOINT0", 0.261799388}, {"LARM_JOINT1", 0.174532925},
                 {"LARM_JOINT3", -0.523598776}})
            r.reference[r.model.joints[static_cast<std::size_t>(r.model.joint_index(joint))].iq] = value;
    }
    std::mt19937 rng(7);
    for (int i = 0; i < 64; ++i) {
        Eigen::VectorXd q = r.reference;
        const double s = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
        for (const robot::Joint& j : r.model.joints) {
            const double lo = std::isfinite(j.lower) ? j.lower : -3.14, hi = std::isfinite(j.upper) ? j.upper : 3.14;
            q[j.iq] += s * (std::uniform_real_distribution<double>(lo, hi)(rng) - q[j.iq]);
        }
        r.postures.push_back(q);
    }
    return r;
}

const Robot& robot_named(int index) {
    static const Robot hrp2 = load("hrp2");
    static const Robot g1 = load("g1");
    return index == 0 ? hrp2 : g1;
}

const char* label(int index) { return index == 0 ? "hrp2" : "g1"; }

bool available(benchmark::State& state, const Robot& r) {
    if (r.urdf.empty() || r.model.joints.empty()) {
        state.SkipWithError("robot data missing");
        return false;
    }
    return true;
}

// The checker alone (forward kinematics done beforehand, one RobotData per posture).
void BM_MimicCheck(benchmark::State& state) {
    const Robot& r = robot_named(static_cast<int>(state.range(0)));
    if (!available(state, r)) return;
    collision::SelfCollisionChecker checker(r.model, r.reference);
    std::vector<robot::RobotData> datas;
    for (const Eigen::VectorXd& q : r.postures) {
        datas.emplace_back(r.model);
        robot::forward_kinematics(r.model, datas.back(), q);
    }
    std::size_t k = 0;
    int colliding = 0;
    for (auto _ : state) {
        colliding += checker.check(datas[k]).colliding;
        k = (k + 1) % datas.size();
    }
    state.SetLabel(label(static_cast<int>(state.range(0))));
    state.counters["colliding_fraction"] = static_cast<double>(colliding) / static_cast<double>(state.iterations());
    state.counters["tested_pairs"] = static_cast<double>(checker.tested_pairs().size());
}

void BM_MimicFkAndCheck(benchmark::State& state) {
    const Robot& r = robot_named(static_cast<int>(state.range(0)));
    if (!available(state, r)) return;
    collision::SelfCollisionChecker checker(r.model, r.reference);
    robot::RobotData data(r.model);
    std::size_t k = 0;
    int colliding = 0;
    for (auto _ : state) {
        robot::forward_kinematics(r.model, data, r.postures[k]);
        colliding += checker.check(data).colliding;
        k = (k + 1) % r.postures.size();
    }
    state.SetLabel(label(static_cast<int>(state.range(0))));
    state.counters["colliding_fraction"] = static_cast<double>(colliding) / static_cast<double>(state.iterations());
}

void BM_MimicDistances(benchmark::State& state) {
    const Robot& r = robot_named(static_cast<int>(state.range(0)));
    if (!available(state, r)) return;
    const collision::SelfCollisionChecker checker(r.model, r.reference);
    collision::CollisionDistance distances(checker, collision::CollisionDistanceOptions{0.05});
    std::vector<robot::RobotData> datas;
    for (std::size_t i = 0; i < r.postures.size(); ++i) {
        const Eigen::VectorXd& from = r.postures[i];
        const Eigen::VectorXd& to = r.postures[(i + 1) % r.postures.size()];
        for (int step = 0; step < 20; ++step) {
            datas.emplace_back(r.model);
            robot::forward_kinematics(r.model, datas.back(), from + (to - from) * (step / 20.0));
            robot::compute_joint_jacobians(r.model, datas.back());
        }
    }
    Eigen::MatrixXd rows(static_cast<Eigen::Index>(checker.tested_pairs().size()), r.model.nv);
    std::size_t k = 0;
    double active = 0;
    for (auto _ : state) {
        Eigen::Index n = 0;
        for (const collision::PairDistance& p : distances.compute(datas[k]))
            collision::CollisionDistance::jacobian_row(r.model, datas[k], p, rows.row(n++));
        active += static_cast<double>(n);
        benchmark::DoNotOptimize(rows.data());
        k = (k + 1) % datas.size();
    }
    state.SetLabel(label(static_cast<int>(state.range(0))));
    state.counters["active_pairs"] = active / static_cast<double>(state.iterations());
}

#if defined(MIMIC_HAVE_DART)
// Baseline: DART sets the joint positions and collides the skeleton's group, yes/no (no contacts).
void BM_DartCollide(benchmark::State& state) {
    const Robot& r = robot_named(static_cast<int>(state.range(0)));
    if (!available(state, r)) return;
    collision::SelfCollisionChecker checker(r.model, r.reference);
    test::DartSelfCollision dart(r.urdf, r.model, checker.tested_pair_names());
    std::size_t k = 0;
    int colliding = 0;
    for (auto _ : state) {
        colliding += dart.collides(r.postures[k]);
        k = (k + 1) % r.postures.size();
    }
    state.SetLabel(label(static_cast<int>(state.range(0))));
    state.counters["colliding_fraction"] = static_cast<double>(colliding) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_DartCollide)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
#endif

BENCHMARK(BM_MimicCheck)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MimicFkAndCheck)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MimicDistances)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
