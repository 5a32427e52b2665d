// Time per solve of the prioritized IK solver on random stacks shaped like the thesis stack on
// HRP-2 (n = 36) and on Unitree G1 (n = 35), against the naive SVD recursion
// (tests/ik_reference_solver.hpp) on the same problems in the same run.
// Counters: median and p99 of the per-call time (us), mean clamps and level solves per call.
#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "src/ik/prioritized_solver.hpp"
#include "tests/ik_random_stack.hpp"
#include "tests/ik_reference_solver.hpp"

namespace {

using mimic::ik::PrioritizedProblem;
using mimic::ik::PrioritizedSolver;
using mimic::test::StackShape;

constexpr int kPool = 256;

// bounded: joint ranges and 100 Hz velocity limits; targets of a few mm / mrad per step.
std::vector<PrioritizedProblem> make_pool(const StackShape& shape, bool bounded) {
    std::vector<PrioritizedProblem> pool;
    std::mt19937_64 rng(1234);
    for (int i = 0; i < kPool; ++i) {
        pool.emplace_back(shape.n, shape.total_rows(), static_cast<int>(shape.rows.size()));
        mimic::test::fill_stack(pool.back(), shape, rng, 0.01);
        if (bounded) mimic::test::fill_joint_bounds(pool.back(), rng, 0.01, 0.02);
    }
    return pool;
}

void report_times(benchmark::State& state, std::vector<double>& us) {
    std::sort(us.begin(), us.end());
    if (us.empty()) return;
    state.counters["median_us"] = us[us.size() / 2];
    state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
}

void solve_pool(benchmark::State& state, const StackShape& shape, bool bounded) {
    const std::vector<PrioritizedProblem> pool = make_pool(shape, bounded);
    PrioritizedSolver solver(shape.n, shape.total_rows(), static_cast<int>(shape.rows.size()));
    std::vector<double> us;
    us.reserve(1 << 20);
    double clamps = 0.0, solves = 0.0, singular = 0.0;
    std::size_t i = 0;
    for (auto _ : state) {
        const auto& p = pool[i++ % kPool];
        const auto t0 = std::chrono::steady_clock::now();
        const auto& report = solver.solve(p);
        const auto t1 = std::chrono::steady_clock::now();
        benchmark::DoNotOptimize(solver.step().data());
        if (us.size() < us.capacity()) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
        clamps += report.clamped_variables;
        solves += report.level_solves;
        singular += report.status == mimic::ik::SolveStatus::singular;
    }
    const double calls = static_cast<double>(i);
    state.counters["clamps"] = clamps / calls;
    state.counters["level_solves"] = solves / calls;
    state.counters["singular_frac"] = singular / calls;
    report_times(state, us);
}

void naive_pool(benchmark::State& state, const StackShape& shape) {
    const std::vector<PrioritizedProblem> pool = make_pool(shape, false);
    std::vector<double> us;
    us.reserve(1 << 20);
    std::size_t i = 0;
    for (auto _ : state) {
        const auto& p = pool[i++ % kPool];
        const auto t0 = std::chrono::steady_clock::now();
        const Eigen::VectorXd dq = mimic::test::reference_prioritized_step(p);
        const auto t1 = std::chrono::steady_clock::now();
        benchmark::DoNotOptimize(dq.data());
        if (us.size() < us.capacity()) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    report_times(state, us);
}

void BM_Hrp2Stack_Solver_Unbounded(benchmark::State& s) { solve_pool(s, mimic::test::hrp2_shape(), false); }
void BM_Hrp2Stack_Solver_Bounded(benchmark::State& s) { solve_pool(s, mimic::test::hrp2_shape(), true); }
void BM_Hrp2Stack_NaiveSvdRecursion(benchmark::State& s) { naive_pool(s, mimic::test::hrp2_shape()); }
void BM_G1Stack_Solver_Unbounded(benchmark::State& s) { solve_pool(s, mimic::test::g1_shape(), false); }
void BM_G1Stack_Solver_Bounded(benchmark::State& s) { solve_pool(s, mimic::test::g1_shape(), true); }
void BM_G1Stack_NaiveSvdRecursion(benchmark::State& s) { naive_pool(s, mimic::test::g1_shape()); }
void BM_Dense36_Solver_Unbounded(benchmark::State& s) {
    solve_pool(s, mimic::test::dense_shape(36, {12, 2, 3, 6, 6, 3, 3, 3}), false);
}
void BM_Dense36_NaiveSvdRecursion(benchmark::State& s) {
    naive_pool(s, mimic::test::dense_shape(36, {12, 2, 3, 6, 6, 3, 3, 3}));
}

BENCHMARK(BM_Hrp2Stack_Solver_Unbounded);
BENCHMARK(BM_Hrp2Stack_Solver_Bounded);
BENCHMARK(BM_Hrp2Stack_NaiveSvdRecursion);
BENCHMARK(BM_G1Stack_Solver_Unbounded);
BENCHMARK(BM_G1Stack_Solver_Bounded);
BENCHMARK(BM_G1Stack_NaiveSvdRecursion);
BENCHMARK(BM_Dense36_Solver_Unbounded);
BENCHMARK(BM_Dense36_NaiveSvdRecursion);

}  // namespace

BENCHMARK_MAIN();
