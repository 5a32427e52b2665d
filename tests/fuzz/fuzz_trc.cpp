// Fuzz target: any bytes into the TRC parser. Only FormatError may escape parse_trc; a take that
// comes back must be consistent (sizes agree, no infinite coordinate, a positive finite rate), and
// the impossible-sample check (src/capture/sample_check.hpp) must count every sample it names once.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "formats/format_error.hpp"
#include "formats/trc_reader.hpp"
#include "src/capture/sample_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const mimic::MarkerTake take = mimic::parse_trc(text, "fuzz.trc");
        if (take.positions().size() != take.frame_count() * take.marker_count() * 3) std::abort();
        if (take.frame_count() == 0 || take.marker_count() == 0) std::abort();
        if (!(take.rate_hz() > 0.0) || !std::isfinite(take.rate_hz())) std::abort();
        for (double v : take.positions())
            if (std::isinf(v)) std::abort();
        for (const auto& r : take.non_finite)
            if (r.frame >= take.frame_count() || r.marker >= take.marker_count() || take.visible(r.frame, r.marker)) std::abort();
        const mimic::capture::SampleCheck check = mimic::capture::check_samples(take);
        std::size_t counted = 0;
        for (std::size_t n : check.per_marker) counted += n;
        if (counted != check.samples.size() || check.samples.size() > take.frame_count() * take.marker_count()) std::abort();
    } catch (const mimic::FormatError&) {
    }
    return 0;
}
