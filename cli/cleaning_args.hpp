// The cleaning flags shared by every command that reads a marker take (hn, retarget, clean,
// batch): how gaps are filled and the low-pass (src/capture/take_cleaning.hpp). Each command adds
// them to its own help under "Cleaning" and copies them into its CleaningOptions.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "src/capture/take_cleaning.hpp"

namespace mimic::cli {

struct CleaningArgs {
    std::string fill = "segments";  // segments (then the smoother), smoother, none
    std::string fill_quality = "fast";  // the segment fill's preset (capture::FillQuality): fast, accurate
    double max_gap_s = capture::CleaningOptions{}.gap_fill.max_gap_s;
    double cutoff_hz = capture::CleaningOptions{}.low_pass_filter.cutoff_hz;
    int order = capture::CleaningOptions{}.low_pass_filter.order;
    bool no_low_pass = false;
    double max_speed_m_s = capture::CleaningOptions{}.samples.max_speed_m_s;
    bool no_sample_check = false;
    // Whether any was given on the command line (a skeleton take refuses them: nothing to clean).
    bool given(const CLI::App& cmd) const;
};

void add_cleaning_options(CLI::App& cmd, CleaningArgs& args);
void apply_cleaning_args(const CleaningArgs& args, capture::CleaningOptions& options);

}  // namespace mimic::cli
