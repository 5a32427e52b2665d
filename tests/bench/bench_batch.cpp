// Batch throughput (issue 5, "batch throughput scaling with --jobs"): the hn job over 12 real takes
// (turned copies of the CMU take, 1854 frames each, read from TRC and written as hn.csv + hn.json)
// with 1 and 2 worker threads in the same run. takes/s of Jobs:2 over Jobs:1 is the scaling
// (ideal 2.0 on this machine's two cores; less when other processes share them or the disk
// serializes the writes).
#include <filesystem>

#include <benchmark/benchmark.h>

#include "src/batch/batch_engine.hpp"
#include "src/batch/hn_job.hpp"
#include "tests/batch_takes.hpp"
#include "tests/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mimic::batch;

constexpr int kTakes = 12;

const fs::path& input_dir() {
    static const fs::path dir = [] {
        const std::string cmu = mimic::test::data_file("mocap/cmu_02_05.c3d");
        if (cmu.empty()) return fs::path();
        const fs::path d = mimic::test::temp_dir("bench_batch");
        mimic::test::turned_copies(cmu, d / "in", kTakes);
        return d;
    }();
    return dir;
}

void BM_BatchHn(benchmark::State& state) {
    if (input_dir().empty()) return state.SkipWithError("cmu_02_05.c3d missing");
    const BatchJob job = make_hn_job({});
    const auto takes = collect_takes({(input_dir() / "in").string()}, job.accepts);
    BatchOptions options;
    options.out_dir = input_dir() / ("out" + std::to_string(state.range(0)));
    options.jobs = unsigned(state.range(0));
    std::size_t frames = 0;
    for (auto _ : state) {
        const auto rows = run_batch(takes, job, options);
        for (const auto& r : rows) frames += r.outcome.frames;
        state.PauseTiming();
        fs::remove_all(options.out_dir);
        state.ResumeTiming();
    }
    state.counters["takes/s"] = benchmark::Counter(double(takes.size() * state.iterations()), benchmark::Counter::kIsRate);
    state.counters["frames/s"] = benchmark::Counter(double(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BatchHn)->ArgName("jobs")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace
