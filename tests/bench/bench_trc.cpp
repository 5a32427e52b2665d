// TRC parsing speed on opensim_subject01_walk1.trc held in memory, against two baselines over the
// same bytes: a bare std::from_chars loop and a bare strtod loop that only turn every numeric
// token into a double (no cells, no header, no checks). parse_trc / from_chars loop is the cost of
// being a reader rather than a number scanner.
#include <benchmark/benchmark.h>

#include <charconv>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "formats/text_file.hpp"
#include "formats/trc_reader.hpp"
#include "tests/test_support.hpp"

namespace {

const std::string& walk_text() {
    static const std::string text = [] {
        const std::string path = mimic::test::data_file("mocap/opensim_subject01_walk1.trc");
        return mimic::read_text_file(path);
    }();
    return text;
}

bool skip(const std::string& text, benchmark::State& state) {
    if (!text.empty()) return false;
    state.SkipWithError("opensim_subject01_walk1.trc not found under ../shared/data/mocap");
    return true;
}

void BM_ParseTrc(benchmark::State& state) {
    const std::string& text = walk_text();
    if (skip(text, state)) return;
    for (auto _ : state) {
        mimic::MarkerTake take = mimic::parse_trc(text, "walk1.trc");
        benchmark::DoNotOptimize(take.positions().data());
    }
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(text.size()));
}

void BM_FromCharsBaseline(benchmark::State& state) {
    const std::string& text = walk_text();
    if (skip(text, state)) return;
    for (auto _ : state) {
        double sum = 0.0;
        const char* p = text.data();
        const char* end = p + text.size();
        while (p < end) {
            while (p < end && (*p == '\t' || *p == '\n' || *p == '\r' || *p == ' ')) ++p;
            const char* q = p;
            while (q < end && *q != '\t' && *q != '\n' && *q != '\r' && *q != ' ') ++q;
            double v = 0.0;
            if (std::from_chars(p, q, v).ec == std::errc()) sum += v;
            p = q;
        }
        benchmark::DoNotOptimize(sum);
    }
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(text.size()));
}

void BM_StrtodBaseline(benchmark::State& state) {
    const std::string& text = walk_text();
    if (skip(text, state)) return;
    for (auto _ : state) {
        double sum = 0.0;
        const char* p = text.c_str();
        const char* end = p + text.size();
        while (p < end) {
            char* q = nullptr;
            const double v = std::strtod(p, &q);
            if (q == p) {  // not a number (header words): skip the token
                while (p < end && *p != '\t' && *p != '\n') ++p;
                ++p;
            } else {
                sum += v;
                p = q;
            }
        }
        benchmark::DoNotOptimize(sum);
    }
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(text.size()));
}

}  // namespace

BENCHMARK(BM_ParseTrc)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FromCharsBaseline)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StrtodBaseline)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
