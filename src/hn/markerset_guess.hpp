// A marker-set profile guessed from a take's labels (mimic markerset guess): each label is read
// as a side (L/R, Left/Right, anywhere in the label) and a body part by the naming patterns labs
// use (Plug-in Gait codes LFHD, LASI, LWRA; CMU's LFWT; long names L_Shoulder, LeftElbow,
// WaistLFront; OpenSim's R.Wrist.Med, r.ASIS_study; a subject prefix "Name:" and case ignored),
// the HN landmarks are built from the parts found (samples/markersets/*.json use the same landmark
// names), and the result is checked against a standing frame: the head on top, the wrists below
// the shoulders, left on the left. The profile is the same JSON a lab writes by hand, so the
// user can read, edit and pass it with --markerset.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "formats/marker_take.hpp"
#include "src/hn/marker_set.hpp"

namespace mimic {

// What a label names on the body.
enum class MarkerPart {
    head_front, head_back, head_side, head_top, head_front_middle, head_back_middle,
    c7, t10, clavicle, sternum, back, sacrum,
    shoulder, shoulder_front, shoulder_back, upper_arm,
    elbow_lateral, elbow_medial, forearm, wrist_radial, wrist_ulnar, wrist, hand,
    asis, psis, thigh, knee_lateral, knee_medial, shank, ankle_lateral, ankle_medial,
    heel, toe, mt1, mt5, midfoot,
    none
};
const char* marker_part_name(MarkerPart part);

struct LabelReading {
    char side = 0;                  // 'L', 'R' or 0
    MarkerPart part = MarkerPart::none;
    std::string key;                // the body part's words, lower case, joined ("wristmed", "fhd")
};
// Reads one label: "Subject:LASI" -> L asis; "r.ASIS_study" -> R asis; "WaistLFront" -> L asis;
// "L.Wrist.Med" -> L wrist_ulnar; "Top.Head" -> head_top. Part none when no pattern fits.
LabelReading read_marker_label(std::string_view label);

struct GuessedMarker {
    std::string label;
    char side = 0;
    MarkerPart part = MarkerPart::none;
};

struct MarkerSetGuess {
    std::string profile_json;  // the profile, as written by `-o` (parse_marker_set reads it)
    MarkerSetProfile profile;
    std::vector<GuessedMarker> placed;         // labels given a part
    std::vector<std::string> unplaced;         // "LAJC: no naming pattern", "LTOE2: a second left toe"
    std::vector<std::string> checks;           // standing-frame checks, passed or not, with figures
    std::vector<std::string> corrections;      // what the checks changed ("sides swapped: ...")
    MarkerSetGaps gaps;                        // HN elements the profile cannot build on this take
    std::size_t standing_frame = 0;            // the frame the checks used
    bool checks_passed = true;
};

// Guesses a profile named `name` for the take's labels (its current labels: select a subject
// first, src/hn/take_subjects.hpp). Never throws for labels it cannot read: they are listed.
MarkerSetGuess guess_marker_set(const MarkerTake& take, const std::string& name = "guessed");

}  // namespace mimic
