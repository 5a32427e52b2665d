// The whole feet-fixed retargeting of one real take (cmu_02_05.c3d, 1854 frames at 120 Hz) on one
// core: read, clean, calibrate, HN, CoM anticipation, IK per frame, evaluation (ZMP, metrics) and
// every output file; against the in-run baselines of the human side alone (read + clean + HN), of
// the FrameSolver's old stopping rule and of session 3's FrameSolver. The same on the walk with
// gaps cut in most markers (bench::cmu_walk_take_with_gaps, written once as a C3D file): the
// cleaning's share of a gappy take (issue 15), the fast fill (the default, its markers on a thread
// per core; and on one thread) against the accurate one in the same run.
// Counter frames_per_second: take frames over the wall time of one iteration.
#include <filesystem>

#include <benchmark/benchmark.h>

#include "formats/c3d_writer.hpp"
#include "formats/capture_file.hpp"
#include "formats/marker_writers.hpp"
#include "formats/skeleton_reader.hpp"
#include "src/hn/marker_placement.hpp"
#include "src/hn/skeleton_map.hpp"
#include "src/hn/synthetic_markers.hpp"
#include "src/hn/hn_take.hpp"
#include "src/pipeline/retarget_take.hpp"
#include "tests/bench/cmu_walk_take.hpp"
#include "tests/test_support.hpp"

namespace {

using namespace mimic;

const std::string& take() {
    static const std::string t = test::data_file("mocap/cmu_02_05.c3d");
    return t;
}

// The gappy walk as a C3D file (retarget_take reads its input from a file); empty without the data.
const std::string& gappy_take() {
    static const std::string t = [] {
        const MarkerTake* gappy = bench::cmu_walk_take_with_gaps();
        if (!gappy) return std::string();
        const std::string path = test::temp_dir("bench_retarget_gappy") + "/cmu_02_05_gappy.c3d";
        write_c3d(*gappy, path);
        return path;
    }();
    return t;
}

const retarget::RobotSetup& hrp2() {
    static const retarget::RobotSetup s = retarget::load_robot_setup("hrp2", "", "");
    return s;
}

void human_side(benchmark::State& state, const std::string& input, hn::HumanOptions options) {
    if (input.empty()) return state.SkipWithError("cmu_02_05.c3d missing");
    options.calibration.target_height_m = hrp2().map.height;
    std::size_t frames = 0;
    for (auto _ : state) {
        const hn::HumanTake h = hn::build_human_take(read_marker_file(input), options);
        frames = h.hn.size();
        benchmark::DoNotOptimize(h.hn.data());
    }
    state.counters["frames_per_second"] = benchmark::Counter(double(frames) * double(state.iterations()), benchmark::Counter::kIsRate);
}

// The FrameSolver as it was before the stall rule (the in-run baseline of BM_WholeRetargetHrp2):
// no warm-start prediction, stop only at error < 1e-6, a step < 1e-4 or 20 iterations, the
// solver's default damping (epsilon 0.05, lambda 0.02), no trust region.
pipeline::RetargetOptions old_stopping_rule() {
    pipeline::RetargetOptions o;
    o.ik.predict = false;
    o.ik.stall_ratio = 1.0;
    o.ik.tolerance = 1e-6;
    o.ik.max_step = 0.0;
    o.ik.solver = ik::SolverSettings{};
    return o;
}

void BM_HumanSideOnly(benchmark::State& state) { human_side(state, take(), hn::HumanOptions{}); }

void whole_retarget(benchmark::State& state, const pipeline::RetargetOptions& options,
                    const std::string& input = take()) {
    if (input.empty()) return state.SkipWithError("cmu_02_05.c3d missing");
    const std::filesystem::path dir = test::temp_dir("bench_retarget");
    pipeline::RetargetSummary summary;
    for (auto _ : state) {
        summary = pipeline::retarget_take(input, hrp2(), options, dir);
    }
    state.counters["frames_per_second"] =
        benchmark::Counter(double(summary.frames) * double(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["ik_us_median"] = summary.metrics.ik_us_median;
    state.counters["ik_us_p99"] = summary.metrics.ik_us_p99;
    state.counters["iterations_mean"] = summary.metrics.iterations_mean;
    const double total = summary.metrics.human_seconds + summary.metrics.ik_seconds + summary.metrics.evaluation_seconds;
    state.counters["human_share"] = summary.metrics.human_seconds / total;
    state.counters["ik_share"] = summary.metrics.ik_seconds / total;
}

// Session 3's FrameSolver (the in-run baseline of this session's changes): the thesis's
// cross-product error for the chest, waist and head, and the CoM level freezing arm joints on
// their bounds for the wrists.
pipeline::RetargetOptions session3() {
    pipeline::RetargetOptions o;
    o.ik.cross_product_directions = true;
    o.ik.com_yields_arm_bounds = false;
    return o;
}

void BM_WholeRetargetHrp2(benchmark::State& state) { whole_retarget(state, pipeline::RetargetOptions{}); }
void BM_WholeRetargetHrp2Session3(benchmark::State& state) { whole_retarget(state, session3()); }
void BM_WholeRetargetHrp2OldStoppingRule(benchmark::State& state) { whole_retarget(state, old_stopping_rule()); }

// The gappy walk: the human side alone and the whole retarget, with the default cleaning (the
// fast segment fill) and with the accurate one (`--fill-quality accurate`, the default before
// issue 15: the in-run baseline).
hn::HumanOptions accurate_fill() {
    hn::HumanOptions o;
    o.cleaning.rigid = capture::rigid_fill_options(capture::FillQuality::accurate);
    return o;
}
void BM_GappyHumanSideOnly(benchmark::State& state) { human_side(state, gappy_take(), hn::HumanOptions{}); }
void BM_GappyHumanSideOnlyAccurateFill(benchmark::State& state) { human_side(state, gappy_take(), accurate_fill()); }
void BM_GappyWholeRetargetHrp2(benchmark::State& state) {
    whole_retarget(state, pipeline::RetargetOptions{}, gappy_take());
}
void BM_GappyWholeRetargetHrp2AccurateFill(benchmark::State& state) {
    pipeline::RetargetOptions o;
    o.human = accurate_fill();
    whole_retarget(state, o, gappy_take());
}
// The default on one thread: what the fast preset alone gains, apart from filling markers side by side.
void BM_GappyWholeRetargetHrp2OneThread(benchmark::State& state) {
    pipeline::RetargetOptions o;
    o.human.cleaning.threads = 1;
    whole_retarget(state, o, gappy_take());
}

// Planning plus IK (issue 17: at least 2,000 frames/s on one core), stepping beside feet fixed in
// the same run, on markers synthesized from Debian's CMU 01_01 (it walks, jumps and turns; 2,750
// frames at 120 Hz): plan_ik_frames_per_second counts the frames over the IK stage's time (the
// solver's set-up, the approach, the plan and every frame's solve), not the reading or the
// evaluation.
const std::string& walk_0101() {
    static const std::string path = [] {
        const std::string bvh = test::debian_bvh("01_01.bvh");
        if (!std::filesystem::exists(bvh)) return std::string();
        SkeletonTake skeleton = read_skeleton(bvh);
        drop_tpose_frame(skeleton);
        const std::string out = test::temp_dir("bench_stepping") + "/01_01.trc";
        write_trc(hn::synthesize_markers(skeleton, hn::map_skeleton(skeleton), hn::find_marker_placement("cmu41")), out);
        return out;
    }();
    return path;
}

void plan_and_ik(benchmark::State& state, pipeline::BalanceMode mode) {
    if (walk_0101().empty()) return state.SkipWithError("Debian's 01_01.bvh missing (assimp-testmodels)");
    pipeline::RetargetOptions o;
    o.mode = mode;
    double ik_seconds = 0;
    int frames = 0, steps = 0;
    for (auto _ : state) {
        const pipeline::RetargetRun run = pipeline::run_retarget(walk_0101(), hrp2(), o);
        ik_seconds += run.metrics.ik_seconds;
        frames += run.metrics.frames;
        steps = run.metrics.stepping.steps;
    }
    state.counters["plan_ik_frames_per_second"] = double(frames) / ik_seconds;
    state.counters["steps"] = steps;
}
void BM_PlanAndIk0101FeetFixed(benchmark::State& state) { plan_and_ik(state, pipeline::BalanceMode::feet_fixed); }
void BM_PlanAndIk0101Stepping(benchmark::State& state) { plan_and_ik(state, pipeline::BalanceMode::stepping); }

BENCHMARK(BM_PlanAndIk0101FeetFixed)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_PlanAndIk0101Stepping)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_HumanSideOnly)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WholeRetargetHrp2OldStoppingRule)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_WholeRetargetHrp2Session3)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_WholeRetargetHrp2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_GappyHumanSideOnlyAccurateFill)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_GappyHumanSideOnly)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_GappyWholeRetargetHrp2AccurateFill)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_GappyWholeRetargetHrp2OneThread)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_GappyWholeRetargetHrp2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
