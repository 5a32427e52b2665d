// Batch throughput (issue 5, "batch throughput scaling with --jobs"), 1 and 2 worker threads in
// the same run, on turned copies of real takes read from TRC: the retarget job (the main one,
// onto hrp2: 4 copies of the standing Plug-in Gait trial, 498 frames each, every output file) and
// the hn job (12 copies of the CMU take, 1854 frames each, written as hn.csv + hn.json). takes/s of jobs:2 over jobs:1 is the scaling
// (ideal 2.0 on this machine's two cores; less when other processes share them or the disk
// serializes the writes: cores_busy tells which). With the kernel's autogroup scheduling on
// (/proc/sys/kernel/sched_autogroup_enabled), a busy shared machine gives the whole process one
// share of CPU whatever its thread count: cores_busy then stays flat and so does takes/s.
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include <sys/resource.h>

#include <benchmark/benchmark.h>

#include "src/batch/batch_engine.hpp"
#include "src/batch/hn_job.hpp"
#include "src/batch/retarget_job.hpp"
#include "src/retarget/robot_setup.hpp"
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

// `count` turned copies of the shared take `name` in a temporary folder (made once per take).
fs::path input_dir(const std::string& name, int count) {
    static std::map<std::string, fs::path> dirs;
    auto& dir = dirs[name];
    if (dir.empty()) {
        const std::string source = mimic::test::data_file(name);
        if (source.empty()) return {};
        dir = mimic::test::temp_dir("bench_batch_" + fs::path(name).stem().string());
        mimic::test::turned_copies(source, dir / "in", count);
    }
    return dir;
}

void run(benchmark::State& state, const BatchJob& job, const fs::path& dir) {
    const auto takes = collect_takes({(dir / "in").string()}, job.accepts);
    BatchOptions options;
    options.out_dir = dir / ("out" + std::to_string(state.range(0)));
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

void BM_BatchRetarget(benchmark::State& state) {
    const fs::path dir = input_dir("mocap/pig_static_trial.c3d", 4);
    if (dir.empty()) return state.SkipWithError("pig_static_trial.c3d missing");
    static const auto setup = std::make_shared<const mimic::retarget::RobotSetup>(mimic::retarget::load_robot_setup("hrp2", "", ""));
    run(state, make_retarget_job(setup, {}), dir);
}
BENCHMARK(BM_BatchRetarget)->ArgName("jobs")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(3.0);

void BM_BatchHn(benchmark::State& state) {
    const fs::path dir = input_dir("mocap/cmu_02_05.c3d", 12);
    if (dir.empty()) return state.SkipWithError("cmu_02_05.c3d missing");
    run(state, make_hn_job({}), dir);
}
BENCHMARK(BM_BatchHn)->ArgName("jobs")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace
BENCHMARK_MAIN();
