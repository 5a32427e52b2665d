// Offline cleaning of a whole marker take, the first stage of the pipeline (thesis 4.2;
// docs/capture-cleaning.md): a marker lost while three of its segment mates are measured is
// rebuilt from them (rigid_segment_fill.hpp), the remaining gaps are bridged by the RTS smoother
// over the constant-acceleration model (rts_gap_fill.hpp), then a zero-phase Butterworth low-pass
// (butterworth.hpp). Every filled sample is marked in the take (MarkerTake::filled).
//
// Used by build_human_take (before calibration and the HN model) and by `mimic clean`, which
// writes the cleaned take itself; the report says, marker by marker, what each step filled.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "formats/marker_take.hpp"
#include "src/capture/butterworth.hpp"
#include "src/capture/rigid_segment_fill.hpp"
#include "src/capture/rts_gap_fill.hpp"
#include "src/capture/sample_check.hpp"

namespace mimic::capture {

struct CleaningOptions {
    // Physically impossible samples (sample_check.hpp) are found first and treated as missing, so
    // the fills below replace them like any other gap.
    SampleCheckOptions samples;
    bool rigid_fill = true;          // with fill_gaps only
    // Every gap where three mates are measured, the short ones too: on the study's 0.1 s gaps the
    // pipeline is 1.19 mm with it against 1.57 mm when the smoother takes gaps under 0.2 s (CMU
    // 02_05), 0.16 against 0.49 mm (Plug-in Gait) (docs/capture-cleaning.md). Without the
    // smoothed pose and the edge blends of rigid_segment_fill.hpp the smoother is the better one on
    // Plug-in Gait's short gaps.
    // The fast preset (FillQuality, rigid_segment_fill.hpp); rigid_fill_options(accurate) for the
    // most accurate fill (`--fill-quality accurate`).
    RigidSegmentFillOptions rigid = rigid_fill_options(FillQuality::fast);
    // Markers the segment fill works on at once (0: one per hardware thread). The output is the
    // same for any count (rigid_segment_fill), so it is not among the options describe_cleaning
    // names; a batch running takes side by side uses 1.
    std::size_t threads = 0;
    bool fill_gaps = true;
    RtsGapFillOptions gap_fill;
    bool low_pass = true;
    ButterworthOptions low_pass_filter;
};

// What cleaning did to one marker, in samples.
struct MarkerCleaning {
    std::size_t missing_before = 0;  // missing in the file, plus the rejected samples
    std::size_t rejected = 0;        // impossible samples (sample_check.hpp) treated as missing
    std::size_t by_segment = 0;      // rebuilt from the segment mates
    std::size_t by_smoother = 0;     // bridged by the RTS smoother
    std::size_t missing_after = 0;   // gaps longer than gap_fill.max_gap_s, or at the take's ends
};

struct CleaningReport {
    std::vector<MarkerCleaning> markers;  // one per marker of the take, in its order
    MarkerCleaning total;
    SampleCheck samples;                  // what the sample check found, before any fill
    bool low_passed = false;
    std::vector<std::string> notes;       // one line per step, for summaries and reports
};

// Cleans `take` in place. `segments`: the marker set's rigid groups; the segment fill takes its
// mates from any marker by default (RigidSegmentFillOptions::mates_from_any_marker), and from these
// groups only when that is off (then empty groups mean no segment fill).
// Throws FormatError naming the take's file for options the take cannot honour: a low-pass cutoff
// at or above its Nyquist frequency, an odd or out-of-range filter order, a negative max gap.
// `checked`: the sample check already run on this take with options.samples (build_human_take
// needs it before it binds the marker set); null: clean_take runs it.
CleaningReport clean_take(MarkerTake& take, const SegmentGroups& segments, const CleaningOptions& options = {},
                          const SampleCheck* checked = nullptr);

// The report as JSON text (what `mimic clean --json` and `mimic batch --do clean` write): input,
// output, frames, rate, the options (describe_cleaning), the totals and per-marker counts in the
// take's order (rejected: the impossible samples), the first rejected samples by marker and frame,
// whether it was low-passed, the notes and the reader's warnings.
std::string cleaning_report_json(const MarkerTake& take, const CleaningReport& report, const CleaningOptions& options,
                                 const std::string& input, const std::string& output);

// One line for the options that change the output ("gaps: segments (fast) then RTS up to 1 s; low-pass:
// zero-phase 6 Hz, order 2 per pass"), for notes and for a batch's --resume record.
std::string describe_cleaning(const CleaningOptions& options);

}  // namespace mimic::capture
