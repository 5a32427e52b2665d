// HN model speed (issue 3): the causal per-frame step (HnBuilder::step) on the calibrated CMU take
// (41 markers), against copying the frame (the floor of any per-frame stage), and the whole human
// side of a take (clean, calibrate, HN) as frames per second. The online budget is 5 us per frame
// for cleaning plus HN (bench_capture measures the online cleaning step).
#include <cstring>
#include <vector>

#include <benchmark/benchmark.h>

#include "formats/c3d_reader.hpp"
#include "src/hn/hn_take.hpp"
#include "tests/test_support.hpp"

namespace {

using namespace mimic;

const MarkerTake* raw_take() {
    static const MarkerTake* take = [] {
        const std::string path = test::data_file("mocap/cmu_02_05.c3d");
        return path.empty() ? nullptr : new MarkerTake(read_c3d(path));
    }();
    return take;
}

const HumanTake* human_take() {
    static const HumanTake* human = raw_take() ? new HumanTake(build_human_take(*raw_take())) : nullptr;
    return human;
}

void BM_CopyFrame(benchmark::State& state) {
    if (!human_take()) return state.SkipWithError("cmu_02_05.c3d missing");
    const MarkerTake& take = human_take()->markers;
    const std::size_t n = take.marker_count() * 3;
    std::vector<double> out(n);
    std::size_t f = 0;
    for (auto _ : state) {
        std::memcpy(out.data(), &take.positions()[f * n], n * sizeof(double));
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
        f = (f + 1) % take.frame_count();
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()));
}
BENCHMARK(BM_CopyFrame);

void BM_HnStep(benchmark::State& state) {
    if (!human_take()) return state.SkipWithError("cmu_02_05.c3d missing");
    const HumanTake& h = *human_take();
    HnBuilder builder(h.marker_set);
    const std::size_t n = h.markers.marker_count() * 3;
    HnFrame frame;
    std::size_t f = 0;
    for (auto _ : state) {
        builder.step(&h.markers.positions()[f * n], frame);
        benchmark::DoNotOptimize(frame);
        f = (f + 1) % h.markers.frame_count();
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()));
}
BENCHMARK(BM_HnStep);

void BM_HumanSideWholeTake(benchmark::State& state) {
    if (!raw_take()) return state.SkipWithError("cmu_02_05.c3d missing");
    for (auto _ : state) {
        HumanTake h = build_human_take(*raw_take());
        benchmark::DoNotOptimize(h.hn.data());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations() * raw_take()->frame_count()));
}
BENCHMARK(BM_HumanSideWholeTake)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
