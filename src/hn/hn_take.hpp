// The human side of one take, from a read MarkerTake to its HN model: choose and bind the marker
// set, calibrate to the floor frame (scaled to the robot), and compute the HN model per frame.
// Cleaning (gap filling, low-pass; src/capture/take_cleaning.hpp) runs first, on every marker.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "formats/marker_take.hpp"
#include "src/hn/floor_calibration.hpp"
#include "src/capture/take_cleaning.hpp"
#include "src/hn/hn_frame.hpp"
#include "src/hn/hn_model.hpp"
#include "src/hn/marker_set.hpp"
#include "src/hn/markerset_guess.hpp"

namespace mimic::hn {

// Offline cleaning before calibration: segments, the RTS smoother, the low-pass
// (src/capture/take_cleaning.hpp).
using CleaningOptions = capture::CleaningOptions;

struct HumanOptions {
    std::string subject;             // the subject of a take of several (labels "NAME:..."; take_subjects.hpp)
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

// Why a take is refused when no built-in marker set builds its HN model and the guess from its
// labels (`guess`, markerset_guess.hpp) does not either: the sets' shares, what the guess could not
// build or which standing-frame check it failed, and where to go (a few lines, each missing
// landmark named once).
std::string no_fitting_marker_set_message(const MarkerTake& take, const MarkerSetGuess& guess,
                                          const MeasuredLabels& measured = {});

// The marker set of a take when none is asked for, the one rule of `hn`, `retarget`, `batch` and
// `inspect`: the built-in set the labels fit (kMarkerSetMinMatch) when it builds every HN
// element; else the guess from the labels when it does and passes its standing-frame checks.
// Throws FormatError(file, no_fitting_marker_set_message(...)) when neither does.
struct MarkerSetChoice {
    MarkerSetProfile profile;
    double match = 0.0;              // share of the profile's markers present (1 for a guess)
    bool guessed = false;
    std::vector<std::string> notes;  // how it was chosen
};
// `measured`: which labels hold a measured, possible sample (MeasuredLabels); empty: all of them.
MarkerSetChoice choose_marker_set(const MarkerTake& take, const MeasuredLabels& measured = {});

// The marker set: options.profile or options.marker_set when given, else choose_marker_set (said
// in the notes). Throws FormatError naming the take's file when no marker set builds the model,
// or the calibration fails.
HumanTake build_human_take(MarkerTake take, const HumanOptions& options = {});

}  // namespace mimic::hn
