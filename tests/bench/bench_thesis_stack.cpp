// The thesis's 8-level stack (REFERENCE section 3, thesis 4.3) on real kinematics, hrp2 and G1:
//   1 both feet 6D, 2 CoM ground (x, y), 3 head position, 4 left wrist 6D, 5 right wrist 6D,
//   6 chest, 7 waist, 8 head orientation vectors.
// Targets come from a moving reachable posture (the starting posture plus slow sinusoids on every
// joint but the legs', feet held where they start), so the converged errors are meaningful.
// Reported: kinematics with every Jacobian the stack needs, one solver iteration (fill + solve +
// integrate), and a converged, warm-started frame (median and p99, iterations, worst final error).
#include <algorithm>
#include <chrono>
#include <vector>

#include <benchmark/benchmark.h>

#include "tests/bench/thesis_stack.hpp"

namespace {

using namespace mimic::bench;

Stack* stack_of(const benchmark::State& state) { return state.range(0) == 0 ? hrp2() : g1(); }

void BM_KinematicsForTheStack(benchmark::State& state) {
    Stack* s = stack_of(state);
    if (!s) return state.SkipWithError("robot data missing");
    for (auto _ : state) {
        update(*s, s->q0);
        benchmark::DoNotOptimize(s->data->com);
    }
}

void BM_SolverIteration(benchmark::State& state) {
    Stack* s = stack_of(state);
    if (!s) return state.SkipWithError("robot data missing");
    set_targets(*s, 40);
    Eigen::VectorXd q = s->q0, lo, hi;
    frame_bounds(*s, q, lo, hi);
    for (auto _ : state) {
        Eigen::VectorXd qi = q;  // always the same, first iteration of a frame
        benchmark::DoNotOptimize(iterate(*s, qi, lo, hi));
    }
}

// A sequence of frames at 120 Hz, each warm-started from the previous solution, iterated until the
// largest task error is below 1e-6 (m or rad) or 20 iterations.
void BM_ConvergedFrame(benchmark::State& state) {
    Stack* s = stack_of(state);
    if (!s) return state.SkipWithError("robot data missing");
    Eigen::VectorXd q = s->q0, lo, hi;
    std::vector<double> times;
    double iterations = 0, worst_final = 0;
    int k = 0;
    for (auto _ : state) {
        state.PauseTiming();
        set_targets(*s, k++);
        state.ResumeTiming();
        const auto t0 = std::chrono::steady_clock::now();
        int it = 0;
        double err = 1.0;
        frame_bounds(*s, q, lo, hi);
        while (it < 20 && (err = iterate(*s, q, lo, hi)) > 1e-6) ++it;
        times.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
        iterations += it;
        if (err > worst_final) worst_final = err, state.counters["worst_level"] = s->worst_level + 1;
    }
    std::sort(times.begin(), times.end());
    state.counters["median_us"] = times[times.size() / 2];
    state.counters["p99_us"] = times[std::min(times.size() - 1, times.size() * 99 / 100)];
    state.counters["iterations"] = iterations / double(times.size());
    state.counters["worst_final_error"] = worst_final;
}

BENCHMARK(BM_KinematicsForTheStack)->Arg(0)->Arg(1)->ArgName("hrp2_0_g1_1");
BENCHMARK(BM_SolverIteration)->Arg(0)->Arg(1)->ArgName("hrp2_0_g1_1");
BENCHMARK(BM_ConvergedFrame)->Arg(0)->Arg(1)->ArgName("hrp2_0_g1_1")->Iterations(600);

}  // namespace

BENCHMARK_MAIN();
