// The human side of one take, from a read MarkerTake to its HN model: choose and bind the marker
// set, calibrate to the floor frame (scaled to the robot), and compute the HN model per frame.
// Cleaning (gap filling, low-pass) runs first, on the markers the marker set uses.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "formats/marker_take.hpp"
#include "src/capture/butterworth.hpp"
#include "src/capture/floor_calibration.hpp"
#include "src/capture/rigid_segment_fill.hpp"
#include "src/capture/rts_gap_fill.hpp"
#include "src/hn/hn_frame.hpp"
#include "src/hn/hn_model.hpp"
#include "src/hn/marker_set.hpp"

namespace mimic {

// Offline cleaning before calibration (thesis 4.2; docs/capture-cleaning.md): a marker lost while
// three of its segment mates are measured is rebuilt from them (the profile's "segments"), the
// remaining gaps are filled by the RTS smoother over the constant-acceleration model, then a
// zero-phase Butterworth low-pass.
struct CleaningOptions {
    bool rigid_fill = true;          // needs the profile's segments; with fill_gaps only
    // Gaps of 0.2 s and more (docs/capture-cleaning.md: at 0.25 s the segment beats the smoother
    // on both real takes by 2x or more; at 0.1 s the smoother is better on the Plug-in Gait take,
    // 0.14 vs 0.23 mm, the segment on CMU, 1.45 vs 1.94 mm).
    capture::RigidSegmentFillOptions rigid = [] {
        capture::RigidSegmentFillOptions o;
        o.min_gap_s = 0.2;
        return o;
    }();
    bool fill_gaps = true;
    capture::RtsGapFillOptions gap_fill;
    bool low_pass = true;
    capture::ButterworthOptions low_pass_filter;
};

struct HumanOptions {
    std::string marker_set;          // built-in name or profile file; empty: chosen from the labels
    std::optional<MarkerSetProfile> profile;  // a profile already loaded; wins over marker_set
    CleaningOptions cleaning;
    CalibrationOptions calibration;  // target_height_m = robot height (0: no scaling)
    HnOptions hn;
};

struct HumanTake {
    MarkerTake markers;              // calibrated: floor frame, scaled
    ResolvedMarkerSet marker_set;
    double marker_set_match = 0.0;   // fraction of the profile's markers found in the take
    FloorCalibration calibration;
    std::vector<HnFrame> hn;
    std::vector<std::string> notes;  // what was chosen or assumed, for the summary and the report
};

// Throws FormatError naming the take's file when the marker set does not fit (listing what each HN
// element needs), or the calibration fails.
HumanTake build_human_take(MarkerTake take, const HumanOptions& options = {});

}  // namespace mimic
