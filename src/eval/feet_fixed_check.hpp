// Does a take suit feet-fixed retargeting (thesis chapter 4)? Issue 5 asks to "say which takes are
// too fast for feet-fixed kinematics and why"; this says it for every take, in metrics.json, the
// report and the command's summary, from three facts:
//  - the performer's feet travel (walking, stepping): the robot's feet are held where they start,
//    so the whole body's targets drift away from it (stepping is the preview-control stage);
//  - the hands move fast: the thesis found HRP-2 unstable with the feet fixed once the performer's
//    hand moved faster than 1 m/s (section 4.5.5, figures 4.9-4.10: the ZMP leaves the support
//    polygon, since kinematic retargeting ignores the inertial forces);
//  - the robot's joints sit on their velocity limits (the solution lags the targets there).
// Targets out of the arm's reach are counted apart (metrics "reachable"/"unreachable").
#pragma once

#include <string>
#include <vector>

#include "src/hn/hn_frame.hpp"

namespace mimic::eval {

struct FeetFixedOptions {
    double max_foot_travel_m = 0.10;      // robot scale: farther than this from the first frame is a step
    double hand_speed_limit_mps = 1.0;    // performer's scale (thesis section 4.5.5)
    double max_fast_hand_fraction = 0.05; // share of frames the faster hand may exceed that speed
    double max_velocity_limit_fraction = 0.05;  // share of frames a joint may run on its velocity limit
};

struct FeetFixedCheck {
    double left_foot_travel_m = 0.0, right_foot_travel_m = 0.0;  // largest horizontal distance from frame 0 (robot scale)
    // The faster hand's speed, in the performer's own scale (HN hands divided by the scale).
    double hand_speed_median_mps = 0.0, hand_speed_p95_mps = 0.0, hand_speed_peak_mps = 0.0;
    double fast_hand_fraction = 0.0;      // frames whose faster hand exceeds hand_speed_limit_mps
    double velocity_limit_fraction = 0.0; // frames with a joint at its velocity limit
    // The three verdicts, and each one's sentence in `reasons` (in this order) when it holds.
    bool feet_travel = false, hands_fast = false, joints_at_velocity_limit = false;
    std::vector<std::string> reasons;     // why the take does not suit; empty when it does
    bool suitable() const { return reasons.empty(); }
};

// hn: the scaled HN model (floor frame, robot scale); scale: robot height / performer height;
// frames_at_velocity_limit: from the solved motion (LimitViolations).
FeetFixedCheck check_feet_fixed(const std::vector<hn::HnFrame>& hn, double scale, double rate_hz,
                                int frames_at_velocity_limit, const FeetFixedOptions& options = {});

}  // namespace mimic::eval
