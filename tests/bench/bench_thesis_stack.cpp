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

void BM_KinematicsForTheStack(benchmark::State& state) {
    Stack* s = stack_of(state);
    if (!s) return state.SkipWithError("robot data missing");
    for (auto _ : state) {
        update(*s, s->q0);
        benchmark::DoNotOptimize(s->data->com);
    }
}

// The state of frame `frame` of a warm-started run: q solved for frames 0 .. frame - 1.
Eigen::VectorXd warm_state(Stack& s, int frame) {
    Eigen::VectorXd q = s.q0;
    s.frame_step.setZero();
    for (int k = 0; k < frame; ++k) {
        set_targets(s, k);
        solve_frame(s, q, true);
    }
    set_targets(s, frame);
    return q;
}

// The first iteration of a warm-started frame (targets one frame ahead of q).
void BM_SolverIteration(benchmark::State& state) {
    Stack* s = stack_of(state);
    if (!s) return state.SkipWithError("robot data missing");
    const Eigen::VectorXd q = warm_state(*s, 40);
    frame_bounds(*s, q, s->lo, s->hi);
    Eigen::VectorXd qi = q;
    for (auto _ : state) {
        qi = q;  // always the same iteration
        benchmark::DoNotOptimize(iterate(*s, qi, s->lo, s->hi));
    }
    state.counters["level_solves"] = s->solver->report().level_solves;
    state.counters["clamped"] = s->solver->report().clamped_variables;
}

// The same iteration's parts: kinematics + filling the 8 levels, and the solve alone.
void BM_IterationParts(benchmark::State& state) {
    Stack* s = stack_of(state);
    if (!s) return state.SkipWithError("robot data missing");
    const Eigen::VectorXd q = warm_state(*s, 40);
    frame_bounds(*s, q, s->lo, s->hi);
    const bool solve_only = state.range(1) == 1;
    fill_stack(*s, q);
    set_step_bounds(*s->problem, q.tail(s->model.num_joints()), s->lo, s->hi, s->no_speed_limit, 1.0);
    for (auto _ : state) {
        if (solve_only)
            benchmark::DoNotOptimize(s->solver->solve(*s->problem).level_solves);
        else
            benchmark::DoNotOptimize(fill_stack(*s, q));
    }
}

// 600 frames at 120 Hz, each warm-started from the previous solution. Modes (second argument):
// 0: iterate until the largest task error is below 1e-6 or 20 iterations (session 1's rule);
// 1: solve_frame's stopping rule (also stop on a damped crawl below 1e-4);
// 2: that rule and the previous frame's motion as the first guess.
// Per-frame times are thread CPU time (the machine is shared; wall time is also given).
void BM_ConvergedFrame(benchmark::State& state) {
    Stack* s = stack_of(state);
    if (!s) return state.SkipWithError("robot data missing");
    const int mode = int(state.range(1));
    Eigen::VectorXd q = s->q0;
    s->frame_step.setZero();
    std::vector<double> cpu, wall;
    double iterations = 0, worst_final = 0;
    int k = 0;
    for (auto _ : state) {
        state.PauseTiming();
        set_targets(*s, k++);
        state.ResumeTiming();
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = thread_cpu_us();
        FrameResult r;
        if (mode == 0) {
            frame_bounds(*s, q, s->lo, s->hi);
            while (r.iterations < 20 && (r.error = iterate(*s, q, s->lo, s->hi)) > 1e-6) ++r.iterations;
        } else {
            r = solve_frame(*s, q, mode == 2);
        }
        cpu.push_back(thread_cpu_us() - c0);
        wall.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
        if (mode == 0) r.error = fill_stack(*s, q);  // the error where the frame ends (untimed)
        iterations += r.iterations;
        if (r.error > worst_final) worst_final = r.error, state.counters["worst_level"] = s->worst_level + 1;
    }
    std::sort(cpu.begin(), cpu.end());
    std::sort(wall.begin(), wall.end());
    state.counters["median_us"] = cpu[cpu.size() / 2];
    state.counters["p99_us"] = cpu[std::min(cpu.size() - 1, cpu.size() * 99 / 100)];
    state.counters["wall_median_us"] = wall[wall.size() / 2];
    state.counters["iterations"] = iterations / double(cpu.size());
    state.counters["worst_final_error"] = worst_final;
}

BENCHMARK(BM_KinematicsForTheStack)->Arg(0)->Arg(1)->ArgName("hrp2_0_g1_1");
BENCHMARK(BM_SolverIteration)->Arg(0)->Arg(1)->ArgName("hrp2_0_g1_1");
BENCHMARK(BM_IterationParts)->ArgsProduct({{0, 1}, {0, 1}})->ArgNames({"hrp2_0_g1_1", "fill_0_solve_1"});
BENCHMARK(BM_ConvergedFrame)
    ->ArgsProduct({{0, 1}, {0, 1, 2}})
    ->ArgNames({"hrp2_0_g1_1", "mode"})
    ->Iterations(600);

}  // namespace

BENCHMARK_MAIN();
