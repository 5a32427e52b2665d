// The ZMP reference per frame from the footprints (issue 17, item 4; thesis 5.1.3.2; REFERENCE
// section 6), the input of the CoM planning (preview_control.hpp, cart_table_exact.hpp).
//
// Single support: the centre of the support foot's sole rectangle (thesis: "the ZMP position is
// given the value of the footprint position of the supporting foot").
// Double support [a, b), from the value it had just before (continuity):
//   - short (shorter than long_double_support_s, and neither the take's first nor last phase):
//     one minimum-jerk move over the whole double support to the sole centre of the foot that
//     supports next (the one still down at b), arriving at b. In a walk that foot is the one that
//     just landed, so this is the thesis's "at the last landed footprint", reached during the
//     double support instead of at once on landing: the reference then has no step, and hrpsys'
//     GaitGenerator likewise moves the ZMP within its double support (0.1 of each 1.0 s step). When
//     the landed foot lifts again at b (it steps twice), the ZMP goes to the other foot, which is
//     the one that will carry the robot: putting it on a foot about to lift would make the CoM
//     arrive too late.
//   - long, or the first or last phase of the take: move to the middle of the two sole centres
//     within transfer_s (the thesis: "the ZMP is to shift towards the middle position of the
//     footprints if the robot remains for a while on this stance"), hold it there, and move to
//     the next support foot during the last transfer_s before the lift, arriving at the lift: the
//     CoM must be over the next support when the other foot leaves the floor, and the preview
//     starts moving it up to 1.6 s ahead of that.
// The take's first double support starts at the middle of the feet (the robot starts at rest).
// Single support straight to the other single support (a bridged run) keeps the reference's
// step: no time is left to move it.
// Minimum jerk as in swing_foot.hpp. Units: m, floor frame.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "src/balance/footprints.hpp"
#include "src/balance/stance_phases.hpp"

namespace mimic::balance {

struct ZmpReferenceOptions {
    double long_double_support_s = 0.8;  // a human walk's double support lasts 0.1-0.2 s
    double transfer_s = 0.2;             // a move of the ZMP in a long double support
};

// The centre of a footprint's sole rectangle (x, y).
Eigen::Vector2d sole_center(const Footprint& f, const SoleRectangle& sole);

// Per frame, for each foot, the index into `footprints` of the footprint it stands on, or -1 in
// swing (from the footprints' frames).
void footprint_per_frame(const std::vector<Footprint>& footprints, std::size_t frame_count, std::vector<int>& left,
                         std::vector<int>& right);

// The reference of every frame of phases.phase (bridged, never flight). footprints: as
// human_footprints made feasible (one per contact interval of `phases`).
std::vector<Eigen::Vector2d> zmp_reference(const StancePhases& phases, const std::vector<Footprint>& footprints,
                                           const SoleRectangle& sole, const ZmpReferenceOptions& options = {});

}  // namespace mimic::balance
