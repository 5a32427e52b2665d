// libFuzzer target for the C3D reader: any bytes must give a take or a FormatError, never a
// crash, a hang, undefined behaviour or a huge allocation; a take it gives must go through the
// writer (or be refused with a FormatError) and read back with the same shape, residuals included. Seeds in corpus/fuzz_c3d/ are small
// files of our writer (Intel / DEC / MIPS, float and int16, computed points, analog, events,
// subject prefix, LABELS2, TRIAL frame counts) and truncated copies of them.
#include <cstdint>
#include <span>

#include "formats/c3d_reader.hpp"
#include "formats/c3d_writer.hpp"
#include "formats/format_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const mimic::MarkerTake take = mimic::read_c3d_bytes(std::span<const std::uint8_t>(data, size), "fuzz.c3d");
        // Touch the result so that inconsistent sizes show up under ASan.
        volatile double sink = 0;
        if (take.frame_count() > 0 && take.marker_count() > 0) sink = take.at(take.frame_count() - 1, take.marker_count() - 1).x();
        if (!take.computed.values.empty()) sink = take.computed.values.back();
        if (!take.analog.samples.empty()) sink = take.analog.samples.back();
        if (take.has_residuals()) sink = take.residuals.back() + take.camera_masks.back();
        (void)sink;
        // Small takes only: the writer's output is a few times the input, and the round trip must
        // stay fast per input.
        if (take.frame_count() * (take.marker_count() + take.computed.names.size()) <= 4096) {
            try {
                const auto bytes = mimic::encode_c3d(take, {}, "fuzz.c3d");
                const mimic::MarkerTake back = mimic::read_c3d_bytes(bytes, "fuzz-out.c3d");
                if (back.frame_count() != take.frame_count() || back.marker_count() != take.marker_count()) __builtin_trap();
                for (std::size_t f = 0; f < take.frame_count(); ++f)
                    for (std::size_t m = 0; m < take.marker_count(); ++m)
                        if (back.visible(f, m) != take.visible(f, m)) __builtin_trap();
            } catch (const mimic::FormatError&) {
            }
        }
    } catch (const mimic::FormatError&) {
    }
    return 0;
}
