// The whole feet-fixed retargeting of one real take (cmu_02_05.c3d, 1854 frames at 120 Hz) on one
// core: read, clean, calibrate, HN, CoM anticipation, IK per frame, evaluation (ZMP, metrics) and
// every output file; against the in-run baseline of the human side alone (read + clean + HN).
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

void BM_WholeRetargetHrp2(benchmark::State& state) {
    if (take().empty()) return state.SkipWithError("cmu_02_05.c3d missing");
    const std::filesystem::path dir = test::temp_dir("bench_retarget");
    retarget::RetargetSummary summary;
    for (auto _ : state) {
        summary = retarget::retarget_take(take(), hrp2(), retarget::RetargetOptions{}, dir);
    }
    state.counters["frames_per_second"] =
        benchmark::Counter(double(summary.frames) * double(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["ik_us_median"] = summary.metrics.ik_us_median;
    state.counters["ik_us_p99"] = summary.metrics.ik_us_p99;
    state.counters["iterations_mean"] = summary.metrics.iterations_mean;
    state.counters["ik_share"] = summary.metrics.ik_seconds / (summary.metrics.human_seconds + summary.metrics.ik_seconds +
                                                                 summary.metrics.evaluation_seconds);
}

BENCHMARK(BM_HumanSideOnly)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WholeRetargetHrp2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
