// Fuzz target: any bytes as a motion.csv (the reader tools and tests use to load a retargeting's
// output back). Only FormatError may escape; a motion that comes back has 7 base rows plus one per
// joint, one column per time, and only finite values (the writer never writes a NaN, so the
// reader never returns one).
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "formats/format_error.hpp"
#include "formats/motion_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const mimic::RobotMotion m = mimic::parse_motion_csv(text, "fuzz.motion.csv");
        if (m.q.rows() != 7 + Eigen::Index(m.joint_names.size())) std::abort();
        if (m.q.cols() != Eigen::Index(m.times.size())) std::abort();
        if (!m.q.allFinite()) std::abort();
        if (!(m.rate_hz >= 0.0)) std::abort();
    } catch (const mimic::FormatError&) {
    }
    return 0;
}
