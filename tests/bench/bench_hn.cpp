// Human-side speed (issue 3): on the CMU walk (41 markers), against copying one frame (the floor
// of any per-frame stage):
//   - online, per frame: the HN step alone (HnBuilder::step) and the whole online pipeline
//     (OnlineHumanPipeline::step: Kalman gap fill, causal Butterworth, floor frame, HN); the
//     budget is 5 us per frame;
//   - offline, per take: build_human_take (rigid + RTS fill, zero-phase Butterworth, floor
//     calibration, HN) as frames per second (items_per_second).
#include <vector>

#include <benchmark/benchmark.h>

#include "src/hn/hn_take.hpp"
#include "src/hn/online_human_pipeline.hpp"
#include "tests/bench/cmu_walk_take.hpp"

namespace {

using namespace mimic;

const hn::HumanTake* human_take() {
    static const hn::HumanTake* human = bench::cmu_walk_take() ? new hn::HumanTake(hn::build_human_take(*bench::cmu_walk_take())) : nullptr;
    return human;
}

void BM_CopyFrame(benchmark::State& state) {
    if (!bench::cmu_walk_take()) return state.SkipWithError("cmu_02_05.c3d missing");
    bench::copy_frames(state, *bench::cmu_walk_take());
}
BENCHMARK(BM_CopyFrame);

void BM_HnStep(benchmark::State& state) {
    if (!human_take()) return state.SkipWithError("cmu_02_05.c3d missing");
    const hn::HumanTake& h = *human_take();
    hn::HnBuilder builder(h.marker_set);
    const std::size_t n = h.markers.marker_count() * 3;
    hn::HnFrame frame;
    std::size_t f = 0;
    for (auto _ : state) {
        builder.step(&h.markers.positions()[f * n], frame);
        benchmark::DoNotOptimize(frame);
        f = (f + 1) % h.markers.frame_count();
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()));
}
BENCHMARK(BM_HnStep);

// The raw take streamed through the online pipeline, calibrated from the offline take's standing
// start (as a live session calibrates before it streams).
void BM_OnlinePipelineFrame(benchmark::State& state) {
    if (!human_take()) return state.SkipWithError("cmu_02_05.c3d missing");
    const hn::HumanTake& h = *human_take();
    const MarkerTake& raw = *bench::cmu_walk_take();
    hn::HnBuilder hn(h.marker_set);
    hn.calibrate_neutral(h.markers, h.calibration.stand_begin, h.calibration.stand_end);
    hn::OnlineHumanPipeline pipeline(raw.marker_count(), raw.rate_hz(), h.calibration, hn);
    const std::size_t n = raw.marker_count() * 3;
    hn::HnFrame frame;
    std::size_t f = 0;
    for (auto _ : state) {
        pipeline.step({&raw.positions()[f * n], n}, frame);
        benchmark::DoNotOptimize(frame);
        if (++f == raw.frame_count()) {
            f = 0;  // the take starts over: so does the stream
            pipeline.reset();
        }
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()));
    state.SetLabel(std::to_string(raw.marker_count()) + " markers");
}
BENCHMARK(BM_OnlinePipelineFrame);

void BM_HumanSideWholeTake(benchmark::State& state) {
    if (!bench::cmu_walk_take()) return state.SkipWithError("cmu_02_05.c3d missing");
    const MarkerTake& raw = *bench::cmu_walk_take();
    for (auto _ : state) {
        hn::HumanTake h = hn::build_human_take(raw);
        benchmark::DoNotOptimize(h.hn.data());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations() * raw.frame_count()));
}
BENCHMARK(BM_HumanSideWholeTake)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
