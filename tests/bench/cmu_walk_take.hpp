// What bench_capture and bench_hn share: the CMU 02_05 walk (41 markers, 1854 frames at 120 Hz)
// read once, and the floor of every per-frame stage, copying one frame, as the baseline the
// per-frame costs are reported against.
#pragma once

#include <cstring>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "formats/c3d_reader.hpp"
#include "tests/test_support.hpp"

namespace mimic::bench {

// The raw take, or nullptr when the data is missing (the benchmarks then skip or use a stand-in).
inline const MarkerTake* cmu_walk_take() {
    static const MarkerTake* take = [] {
        const std::string path = test::data_file("mocap/cmu_02_05.c3d");
        return path.empty() ? nullptr : new MarkerTake(read_c3d(path));
    }();
    return take;
}

// Baseline: copy frame f of `take` (cycling through the take), one frame per iteration.
inline void copy_frames(benchmark::State& state, const MarkerTake& take) {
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

}  // namespace mimic::bench
