#include "cli/cleaning_args.hpp"

#include <cstdlib>

namespace mimic::cli {

namespace {

constexpr const char* kGroup = "Cleaning (marker takes)";
const char* const kFlags[] = {"--fill", "--fill-quality", "--max-gap", "--cutoff", "--filter-order", "--no-low-pass",
                              "--max-speed", "--no-sample-check"};

}  // namespace

bool CleaningArgs::given(const CLI::App& cmd) const {
    for (const char* flag : kFlags)
        if (cmd.count(flag) > 0) return true;
    return false;
}

void add_cleaning_options(CLI::App& cmd, CleaningArgs& a) {
    cmd.add_option("--fill", a.fill,
                   "gap filling: segments (a marker rebuilt from three measured mates on its segment, found in the "
                   "data; the RTS smoother for the rest), smoother (RTS only), none (gaps stay missing)")
        ->check(CLI::IsMember({"segments", "smoother", "none"}))
        ->capture_default_str()
        ->group(kGroup);
    cmd.add_option("--fill-quality", a.fill_quality,
                   "segment fill: fast (the mate sets averaged per gap reuse the first one's cross-validated "
                   "setting) or accurate (each searches its own: up to 0.1 mm better, about 2.5 times the time)")
        ->check(CLI::IsMember({"fast", "accurate"}))
        ->capture_default_str()
        ->group(kGroup);
    cmd.add_option("--max-gap", a.max_gap_s, "longest gap in s the RTS smoother bridges; longer ones stay missing")
        ->check(CLI::Range(0.0, 1e6))
        ->capture_default_str()
        ->group(kGroup);
    cmd.add_option("--cutoff", a.cutoff_hz,
                   "zero-phase Butterworth low-pass cutoff in Hz (6 suits gait, Winter 2009; fast strikes and dance "
                   "want 10-15); below half the take's rate")
        ->check(CLI::PositiveNumber)
        ->capture_default_str()
        ->group(kGroup);
    cmd.add_option("--filter-order", a.order, "Butterworth order per pass (even; run forward and backward)")
        ->check(CLI::Validator(
            [](std::string& v) {
                const int n = std::atoi(v.c_str());
                return n >= 2 && n <= 16 && n % 2 == 0 ? std::string() : "the order must be even, 2 to 16, got " + v;
            },
            "EVEN 2-16"))
        ->capture_default_str()
        ->group(kGroup);
    cmd.add_flag("--no-low-pass", a.no_low_pass, "keep the samples unfiltered")->group(kGroup);
    cmd.add_option("--max-speed", a.max_speed_m_s,
                   "a sample farther from its track's neighbours than this speed in m/s carries a body point is "
                   "impossible: treated as missing and filled, like a sample far outside the take's capture volume "
                   "or a non-finite one (50: above the fastest body point in sport; raise it for markers on "
                   "equipment; docs/capture-cleaning.md)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str()
        ->group(kGroup);
    cmd.add_flag("--no-sample-check", a.no_sample_check,
                 "do not look for impossible samples: hn and retarget then refuse a take that has one, naming it")
        ->group(kGroup);
}

void apply_cleaning_args(const CleaningArgs& a, capture::CleaningOptions& o) {
    o.fill_gaps = a.fill != "none";
    o.rigid_fill = a.fill == "segments";
    o.rigid = capture::rigid_fill_options(a.fill_quality == "accurate" ? capture::FillQuality::accurate
                                                                       : capture::FillQuality::fast);
    o.gap_fill.max_gap_s = a.max_gap_s;
    o.low_pass = !a.no_low_pass;
    o.low_pass_filter.cutoff_hz = a.cutoff_hz;
    o.low_pass_filter.order = a.order;
    o.samples.enabled = !a.no_sample_check;
    o.samples.max_speed_m_s = a.max_speed_m_s;
}

}  // namespace mimic::cli
