// Capture-cleaning speed (issue 3, part 5):
//   - online, per frame of 41 markers: Kalman step + causal Butterworth, against a plain copy of
//     the frame (the floor of any per-frame stage); the budget is 5 us per frame with the HN model
//     (bench_hn measures the whole online pipeline).
//   - offline, per take: RTS fill + zero-phase Butterworth, against copying the take and against
//     linear interpolation; reported as frames per second (items_per_second).
//   - offline, per take: the rigid-segment fill of that gap in every marker, the local track
//     bridged by regression on the neighbours (the accurate fill: averaged over 4 mate sets and two
//     members; the one best-rehearsed set alone; the fast fill, the pipeline's default) against the
//     straight bridge.
// Input: cmu_02_05.c3d (1854 frames, 41 markers) with a 0.25 s gap cut in every marker, or a
// synthetic take of the same size when the data is absent.
#include <algorithm>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "src/capture/butterworth.hpp"
#include "src/capture/interpolation_gap_fill.hpp"
#include "src/capture/kalman_gap_fill.hpp"
#include "src/capture/rigid_segment_fill.hpp"
#include "src/capture/rts_gap_fill.hpp"
#include "tests/capture_synthetic.hpp"
#include "tests/bench/cmu_walk_take.hpp"

namespace {

using mimic::MarkerTake;

const MarkerTake& take_with_gaps() {
    static const MarkerTake take = [] {
        const MarkerTake* cmu = mimic::bench::cmu_walk_take();
        MarkerTake t = cmu ? *cmu : mimic::test::smooth_take(41, 120.0, 1854, 0.5e-3);
        std::mt19937_64 rng(3);
        const std::size_t gap = 30;
        for (std::size_t m = 0; m < t.marker_count(); ++m) {
            const std::size_t first = 12 + std::size_t(rng() % (t.frame_count() - gap - 24));
            for (std::size_t f = first; f < first + gap; ++f) t.set_missing(f, m);
        }
        return t;
    }();
    return take;
}

void BM_OnlineCopyFrame(benchmark::State& state) { mimic::bench::copy_frames(state, take_with_gaps()); }
BENCHMARK(BM_OnlineCopyFrame);

void BM_OnlineKalmanButterworthFrame(benchmark::State& state) {
    const MarkerTake& take = take_with_gaps();
    const std::size_t markers = take.marker_count(), n = markers * 3;
    mimic::capture::KalmanGapFiller kalman(markers, take.rate_hz());
    mimic::capture::CausalButterworth lowpass(mimic::capture::ButterworthOptions{}, take.rate_hz(), n);
    std::vector<double> filled(n), out(n);
    std::vector<std::uint8_t> predicted(markers);
    std::size_t f = 0;
    for (auto _ : state) {
        kalman.step({&take.positions()[f * n], n}, filled, predicted);
        lowpass.step(filled, out);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
        if (++f == take.frame_count()) {
            f = 0;  // the take starts over: so does the stream
            kalman.reset();
            lowpass.reset();
        }
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()));
    state.SetLabel(std::to_string(markers) + " markers");
}
BENCHMARK(BM_OnlineKalmanButterworthFrame);

void BM_OfflineCopyTake(benchmark::State& state) {
    const MarkerTake& take = take_with_gaps();
    for (auto _ : state) {
        MarkerTake work = take;
        benchmark::DoNotOptimize(work.positions().data());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations() * take.frame_count()));
}
BENCHMARK(BM_OfflineCopyTake)->Unit(benchmark::kMicrosecond);

void BM_OfflineLinearFill(benchmark::State& state) {
    const MarkerTake& take = take_with_gaps();
    for (auto _ : state) {
        MarkerTake work = take;
        mimic::capture::linear_fill(work);
        benchmark::DoNotOptimize(work.positions().data());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations() * take.frame_count()));
}
BENCHMARK(BM_OfflineLinearFill)->Unit(benchmark::kMicrosecond);

void BM_OfflineRtsZeroPhase(benchmark::State& state) {
    const MarkerTake& take = take_with_gaps();
    for (auto _ : state) {
        MarkerTake work = take;
        mimic::capture::rts_fill(work);
        mimic::capture::zero_phase_lowpass(work);
        benchmark::DoNotOptimize(work.positions().data());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations() * take.frame_count()));
}
BENCHMARK(BM_OfflineRtsZeroPhase)->Unit(benchmark::kMicrosecond);

// Every marker a candidate mate (the default), so the groups only need to name the markers.
void rigid_fill_every_gap(benchmark::State& state, mimic::capture::LocalFill bridge, std::size_t mate_sets = 0,
                          mimic::capture::FillQuality quality = mimic::capture::FillQuality::accurate) {
    const MarkerTake& take = take_with_gaps();
    mimic::capture::RigidSegmentFillOptions options = mimic::capture::rigid_fill_options(quality);
    options.local_fill = bridge;
    if (mate_sets > 0) options.mate_sets = mate_sets;
    if (mate_sets == 1) options.raw_pose_member = options.centroid_frame_member = false;  // the set alone
    std::size_t filled = 0;
    for (auto _ : state) {
        MarkerTake work = take;
        filled = mimic::capture::rigid_segment_fill(work, {take.names()}, options).filled;
        benchmark::DoNotOptimize(work.positions().data());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations() * take.frame_count()));
    state.SetLabel(std::to_string(filled) + " samples filled");
}

void BM_OfflineRigidStraightBridge(benchmark::State& state) {
    rigid_fill_every_gap(state, mimic::capture::LocalFill::linear);
}
BENCHMARK(BM_OfflineRigidStraightBridge)->Unit(benchmark::kMillisecond);

// The regression bridge of the best-rehearsed mate set alone (no average over sets).
void BM_OfflineRigidRegressionOneSet(benchmark::State& state) {
    rigid_fill_every_gap(state, mimic::capture::LocalFill::regression, 1);
}
BENCHMARK(BM_OfflineRigidRegressionOneSet)->Unit(benchmark::kMillisecond);

// The accurate fill (`--fill-quality accurate`, the default before issue 15).
void BM_OfflineRigidRegressionBridge(benchmark::State& state) {
    rigid_fill_every_gap(state, mimic::capture::LocalFill::regression);
}
BENCHMARK(BM_OfflineRigidRegressionBridge)->Unit(benchmark::kMillisecond);

// The pipeline's default, FillQuality::fast, one thread.
void BM_OfflineRigidFastFill(benchmark::State& state) {
    rigid_fill_every_gap(state, mimic::capture::LocalFill::regression, 0, mimic::capture::FillQuality::fast);
}
BENCHMARK(BM_OfflineRigidFastFill)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
