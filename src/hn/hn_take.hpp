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
    // Every gap where three mates are measured, the short ones too: on the study's 0.1 s gaps the
    // pipeline is 1.19 mm with it against 1.57 mm when the smoother takes gaps under 0.2 s (CMU
    // 02_05), 0.16 against 0.49 mm (Plug-in Gait) (docs/capture-cleaning.md; in session 4, before
    // the smoothed pose and the edge blends, the smoother won on Plug-in Gait and the segment
    // started at 0.2 s).
    capture::RigidSegmentFillOptions rigid;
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
