// A marker-set profile guessed from a take's labels (mimic markerset guess): each label is read
// as a side and a body part by naming patterns (marker_labels.hpp), the HN landmarks are built from the parts found (samples/markersets/*.json use the same landmark
// names), and the result is checked against a standing frame: the head on top, the wrists below
// the shoulders, left on the left. The profile is the same JSON a lab writes by hand, so the
// user can read, edit and pass it with --markerset.
#pragma once

#include <string>
#include <vector>

#include "formats/marker_take.hpp"
#include "src/hn/marker_labels.hpp"
#include "src/hn/marker_set.hpp"

namespace mimic::hn {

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
    std::vector<std::string> assumptions;      // what the profile assumes instead of measuring (a virtual head)
    MarkerSetGaps gaps;                        // HN elements the profile cannot build on this take
    std::size_t standing_frame = 0;            // the frame the checks used
    bool checks_passed = true;
};

// Guesses a profile named `name` for the take's labels (its current labels: select a subject
// first, src/hn/take_subjects.hpp). Never throws for labels it cannot read: they are listed.
MarkerSetGuess guess_marker_set(const MarkerTake& take, const std::string& name = "guessed");

}  // namespace mimic::hn
