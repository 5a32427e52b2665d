// Judgements about a skeleton take that its file does not state: the length unit, and whether the
// first frame is the calibration T-pose that CMU's BVH conversions prepend (REFERENCE.md §7).
#pragma once

#include <string>

#include "skeleton_take.hpp"

namespace mimic {

// CMU's BVH conversion (cgspeed.com, B. Hahne 2008) scales the ASF/AMC skeleton so that one unit
// is (1/0.45) * 2.54 / 100 m: AMC lengths are inches times 0.45.
inline constexpr double kCmuBvhMetresPerUnit = (1.0 / 0.45) * 2.54 / 100.0;  // 0.056444 m

struct UnitGuess {
    double to_metres = 1.0;
    std::string units;   // "m", "cmu", "cm" or "mm"
    std::string reason;  // one line for provenance, e.g. "rest-pose height 31.2 units looks like CMU ..."
};

// Guesses the unit from the rest-pose height of the skeleton in file units: the candidate whose
// height in metres is nearest (on a log scale) to an adult's 1.7 m. Boundaries: below 7.2 units
// metres, below 71 units the CMU unit, below 537 units centimetres, else millimetres.
UnitGuess guess_units_from_height(double rest_height_units);

// Height of the rest pose: the largest extent of the joint positions along any axis (the T-pose
// arm span is about the body height, so either extent gives the scale).
double rest_height(const SkeletonTake& take);

struct TposeCheck {
    bool tpose = false;
    double jump_deg = 0.0;        // largest joint rotation change from frame 0 to frame 1
    double typical_step_deg = 0.0;  // median of the same over the next frames
    bool arms_horizontal = false;  // hands level and spread (needs joints named like LeftHand/RightWrist)
    bool near_rest = false;        // every non-root joint within 20 deg of its rest rotation
    std::string reason;
};

// A leading T-pose: frame 0 jumps away from the motion (jump > 10 deg and > 4 x the typical
// frame-to-frame step) and is a T-pose (arms horizontal, or all joints near their rest rotation).
TposeCheck detect_tpose_first_frame(const SkeletonTake& take);

}  // namespace mimic
