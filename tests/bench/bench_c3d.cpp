// C3D reading speed on cmu_02_05.c3d (41 markers x 1854 frames, 1.2 MB). Baseline in the same
// run: reading the file's bytes into memory with std::ifstream, so the ratio of the two shows what
// parsing adds on top of I/O. Target: read_c3d under 15 ms.
#include <fstream>
#include <iterator>
#include <vector>

#include <benchmark/benchmark.h>

#include "formats/c3d_reader.hpp"
#include "tests/test_support.hpp"

namespace {

std::string take_path() { return mimic::test::data_file("mocap/cmu_02_05.c3d"); }

std::vector<std::uint8_t> slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    in.seekg(0, std::ios::end);
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(in.tellg()));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
    return bytes;
}

void BM_ReadFileBytes(benchmark::State& state) {
    const std::string path = take_path();
    if (path.empty()) return state.SkipWithError("cmu_02_05.c3d missing");
    std::size_t size = 0;
    for (auto _ : state) {
        auto bytes = slurp(path);
        size = bytes.size();
        benchmark::DoNotOptimize(bytes.data());
    }
    state.SetBytesProcessed(std::int64_t(state.iterations() * size));
}
BENCHMARK(BM_ReadFileBytes)->Unit(benchmark::kMillisecond);

void BM_ReadC3d(benchmark::State& state) {
    const std::string path = take_path();
    if (path.empty()) return state.SkipWithError("cmu_02_05.c3d missing");
    std::size_t size = slurp(path).size();
    for (auto _ : state) {
        auto take = mimic::read_c3d(path);
        benchmark::DoNotOptimize(take.positions().data());
    }
    state.SetBytesProcessed(std::int64_t(state.iterations() * size));
}
BENCHMARK(BM_ReadC3d)->Unit(benchmark::kMillisecond);

// Parsing alone, from bytes already in memory.
void BM_ParseC3dBytes(benchmark::State& state) {
    const std::string path = take_path();
    if (path.empty()) return state.SkipWithError("cmu_02_05.c3d missing");
    const auto bytes = slurp(path);
    for (auto _ : state) {
        auto take = mimic::read_c3d_bytes(bytes, "cmu_02_05.c3d");
        benchmark::DoNotOptimize(take.positions().data());
    }
    state.SetBytesProcessed(std::int64_t(state.iterations() * bytes.size()));
}
BENCHMARK(BM_ParseC3dBytes)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
