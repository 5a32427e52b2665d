// libFuzzer target for the C3D reader: any bytes must give a take or a FormatError, never a
// crash, a hang, undefined behaviour or a huge allocation. Seeds in corpus/fuzz_c3d/ are small
// files of our writer (Intel / DEC / MIPS, float and int16, computed points, analog, events,
// subject prefix, LABELS2, TRIAL frame counts) and truncated copies of them.
#include <cstdint>
#include <span>

#include "formats/c3d_reader.hpp"
#include "formats/format_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const mimic::MarkerTake take = mimic::read_c3d_bytes(std::span<const std::uint8_t>(data, size), "fuzz.c3d");
        // Touch the result so that inconsistent sizes show up under ASan.
        volatile double sink = 0;
        if (take.frame_count() > 0 && take.marker_count() > 0) sink = take.at(take.frame_count() - 1, take.marker_count() - 1).x();
        if (!take.computed.values.empty()) sink = take.computed.values.back();
        if (!take.analog.samples.empty()) sink = take.analog.samples.back();
        (void)sink;
    } catch (const mimic::FormatError&) {
    }
    return 0;
}
