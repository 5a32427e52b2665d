// The whole feet-fixed retargeting of one real take (cmu_02_05.c3d, 1854 frames at 120 Hz) on one
// core: read, clean, calibrate, HN, CoM anticipation, IK per frame, evaluation (ZMP, metrics) and
// every output file; against the in-run baselines of the human side alone (read + clean + HN), of
// the FrameSolver's old stopping rule and of session 3's FrameSolver.
// Counter frames_per_second: take frames over the wall time of one iteration.
#include <filesystem>

#include <benchmark/benchmark.h>

#include "formats/capture_file.hpp"
#include "src/hn/hn_take.hpp"
#include "src/retarget/retarget_take.hpp"
#include "tests/test_support.hpp"

namespace {

using namespace mimic;

const std::string& take() {
    static const std::string t = test::data_file("mocap/cmu_02_05.c3d");
    return t;
}

const retarget::RobotSetup& hrp2() {
    static const retarget::RobotSetup s = retarget::load_robot_setup("hrp2", "", "");
    return s;
}

void BM_HumanSideOnly(benchmark::State& state) {
    if (take().empty()) return state.SkipWithError("cmu_02_05.c3d missing");
    HumanOptions options;
    options.calibration.target_height_m = hrp2().map.height;
    std::size_t frames = 0;
    for (auto _ : state) {
        const HumanTake h = build_human_take(read_marker_file(take()), options);
        frames = h.hn.size();
        benchmark::DoNotOptimize(h.hn.data());
    }
    state.counters["frames_per_second"] = benchmark::Counter(double(frames) * double(state.iterations()), benchmark::Counter::kIsRate);
}

// The FrameSolver as it was before the stall rule (the in-run baseline of BM_WholeRetargetHrp2):
// no warm-start prediction, stop only at error < 1e-6, a step < 1e-4 or 20 iterations, the
// solver's default damping (epsilon 0.05, lambda 0.02), no trust region.
retarget::RetargetOptions old_stopping_rule() {
    retarget::RetargetOptions o;
    o.ik.predict = false;
    o.ik.stall_ratio = 1.0;
    o.ik.tolerance = 1e-6;
    o.ik.max_step = 0.0;
    o.ik.solver = ik::SolverSettings{};
    return o;
}

void whole_retarget(benchmark::State& state, const retarget::RetargetOptions& options) {
    if (take().empty()) return state.SkipWithError("cmu_02_05.c3d missing");
    const std::filesystem::path dir = test::temp_dir("bench_retarget");
    retarget::RetargetSummary summary;
    for (auto _ : state) {
        summary = retarget::retarget_take(take(), hrp2(), options, dir);
    }
    state.counters["frames_per_second"] =
        benchmark::Counter(double(summary.frames) * double(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["ik_us_median"] = summary.metrics.ik_us_median;
    state.counters["ik_us_p99"] = summary.metrics.ik_us_p99;
    state.counters["iterations_mean"] = summary.metrics.iterations_mean;
    state.counters["ik_share"] = summary.metrics.ik_seconds / (summary.metrics.human_seconds + summary.metrics.ik_seconds +
                                                                 summary.metrics.evaluation_seconds);
}

// Session 3's FrameSolver (the in-run baseline of this session's changes): the thesis's
// cross-product error for the chest, waist and head, and the CoM level freezing arm joints on
// their bounds for the wrists.
retarget::RetargetOptions session3() {
    retarget::RetargetOptions o;
    o.ik.cross_product_directions = true;
    o.ik.com_yields_arm_bounds = false;
    return o;
}

void BM_WholeRetargetHrp2(benchmark::State& state) { whole_retarget(state, retarget::RetargetOptions{}); }
void BM_WholeRetargetHrp2Session3(benchmark::State& state) { whole_retarget(state, session3()); }
void BM_WholeRetargetHrp2OldStoppingRule(benchmark::State& state) { whole_retarget(state, old_stopping_rule()); }

BENCHMARK(BM_HumanSideOnly)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WholeRetargetHrp2OldStoppingRule)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_WholeRetargetHrp2Session3)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_WholeRetargetHrp2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
