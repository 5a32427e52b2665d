// What bench_capture, bench_hn and bench_retarget share: the CMU 02_05 walk (41 markers, 1854
// frames at 120 Hz) read once; the same walk with gaps cut in most markers (issue 15: the cleaning
// must not dominate a gappy take); and the floor of every per-frame stage, copying one frame, as
// the baseline the per-frame costs are reported against.
#pragma once

#include <cstring>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "formats/c3d_reader.hpp"
#include "src/capture/gap_fill_evaluation.hpp"
#include "src/capture/gap_runs.hpp"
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

// The walk with one gap cut in three markers of every four (all but every fourth in the take's
// order: 31 of 41), over measured samples only (capture::plan_gap_trials, fixed seed), the gap
// lengths cycling through the study's 0.1, 0.25, 0.5 and 1 s: a take with gaps in most markers,
// short and long, as a real capture with many occlusions has (the squat of issue 15). nullptr
// when the data is missing.
inline const MarkerTake* cmu_walk_take_with_gaps() {
    static const MarkerTake* take = []() -> const MarkerTake* {
        const MarkerTake* raw = cmu_walk_take();
        if (!raw) return nullptr;
        auto* gappy = new MarkerTake(*raw);
        constexpr double kGapsS[] = {0.1, 0.25, 0.5, 1.0};
        std::size_t cut = 0;
        for (std::size_t m = 0; m < raw->marker_count(); ++m) {
            if (m % 4 == 3) continue;
            const std::size_t frames = capture::frames_for(kGapsS[cut++ % 4], raw->rate_hz());
            for (const auto& t : capture::plan_gap_trials(*raw, {m}, frames, 1, 12, 20261221 + m))
                for (std::size_t f = t.first; f < t.first + t.count; ++f) gappy->set_missing(f, m);
        }
        return gappy;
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
