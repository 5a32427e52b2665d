// Batch throughput (issue 5, "batch throughput scaling with --jobs"): the hn job over 12 real takes
// (turned copies of the CMU take, 1854 frames each, read from TRC and written as hn.csv + hn.json)
// with 1 and 2 worker threads in the same run. takes/s of jobs:2 over jobs:1 is the scaling
// (ideal 2.0 on this machine's two cores; less when other processes share them or the disk
// serializes the writes: cores_busy tells which). With the kernel's autogroup scheduling on
// (/proc/sys/kernel/sched_autogroup_enabled), a busy shared machine gives the whole process one
// share of CPU whatever its thread count: cores_busy then stays flat and so does takes/s.
#include <filesystem>

#include <sys/resource.h>

#include <benchmark/benchmark.h>

#include "src/batch/batch_engine.hpp"
#include "src/batch/hn_job.hpp"
#include "tests/batch_takes.hpp"
#include "tests/test_support.hpp"

namespace {

// CPU seconds of the whole process (all threads), user + system.
double process_cpu_s() {
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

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
    double cpu_s = 0.0;
    for (auto _ : state) {
        const double cpu0 = process_cpu_s();
        const auto rows = run_batch(takes, job, options);
        cpu_s += process_cpu_s() - cpu0;
        for (const auto& r : rows) frames += r.outcome.frames;
        state.PauseTiming();
        fs::remove_all(options.out_dir);
        state.ResumeTiming();
    }
    // Cores kept busy: process CPU time over wall time (ideal: the thread count). Below it, the
    // machine is shared or the takes wait on the disk.
    state.counters["cores_busy"] = benchmark::Counter(cpu_s, benchmark::Counter::kIsRate);
    state.counters["cpu_ms/take"] = 1e3 * cpu_s / double(takes.size() * state.iterations());
    state.counters["takes/s"] = benchmark::Counter(double(takes.size() * state.iterations()), benchmark::Counter::kIsRate);
    state.counters["frames/s"] = benchmark::Counter(double(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BatchHn)->ArgName("jobs")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace
BENCHMARK_MAIN();
