// The whole-take balance plan (issue 17 step 0; docs/ARCHITECTURE.md): computed from the whole
// human take before the IK, read by it frame by frame. Per frame: the support phase, both foot
// poses (the foot links' world placements the IK holds), which feet are in contact, the support
// polygon, the ZMP reference and the CoM reference (its ground projection).
//
// One planner per way of keeping balance:
//   feet fixed (thesis chapter 4): the feet stay where the starting posture puts them, both on the
//     floor on every frame; the CoM from the anticipation model (eq. 4.15, com_anticipation.hpp)
//     driven by the stance of the performer's feet; the ZMP reference is the CoM's ground
//     projection (the anticipation model is quasi-static: it places the CoM, not its acceleration).
//   stepping (thesis chapter 5): planned footprints and the CoM from preview control.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/balance/com_anticipation.hpp"
#include "src/balance/stepping_plan.hpp"
#include "src/balance/stance_detection.hpp"
#include "src/hn/hn_frame.hpp"
#include "src/robot/spatial.hpp"

namespace mimic::balance {

// A foot's sole in its link's frame: the rectangle's corners (on the sole plane) and its centre;
// the sole frame (x forward, z the sole's normal) in the link's frame and the rectangle in it.
struct SoleShape {
    std::array<Eigen::Vector3d, 4> corners{};
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    robot::SE3 frame;
    double length = 0.0, width = 0.0;
    Eigen::Vector2d rectangle_center = Eigen::Vector2d::Zero();  // in the sole frame
};

struct PlanFrame {
    Stance stance = Stance::double_support;
    robot::SE3 left_foot, right_foot;  // the foot links' world poses
    bool left_contact = true, right_contact = true;
    // Convex hull (counter-clockwise, world x y) of the soles in contact.
    std::vector<Eigen::Vector2d> support;
    Eigen::Vector2d zmp_reference = Eigen::Vector2d::Zero();
    Eigen::Vector2d com = Eigen::Vector2d::Zero();  // CoM ground projection target
    // Where the footprints' adjustments moved the feet from the performer's (scaled) footprints:
    // the upper-body targets are shifted by it so the planned feet can carry them (thesis 5.3.2).
    Eigen::Vector2d target_shift = Eigen::Vector2d::Zero();
};

struct BalancePlan {
    std::string mode;  // "feet-fixed" or "stepping"
    std::vector<PlanFrame> frames;
    // Frames the robot plays before frames[0], not part of the motion (the stepping plan's
    // standing lead-in, over which its CoM starts from rest); their upper-body targets are frame 0's.
    std::vector<PlanFrame> lead_in;
    double com_height_m = 0.0;  // the cart-table model's z_c: the CoM's height at the start
    int steps = 0;              // swings of either foot
    int footprints = 0;         // stances of either foot, the starting ones included
    int footprints_adjusted = 0;
    std::vector<std::string> notes;
};

// The robot at the start of the motion: where its feet are, their soles, and where its CoM is.
struct RobotFeetStart {
    robot::SE3 left_foot, right_foot;
    SoleShape left_sole, right_sole;
    Eigen::Vector2d com = Eigen::Vector2d::Zero();
    double com_height_m = 0.0;  // above the floor
};

struct FeetFixedOptions {
    StanceOptions stance;
    ComAnticipationOptions com;
};

// The soles' corners in the world at these foot poses (left's four, then right's): the corners of
// the support polygon before the hull.
std::array<Eigen::Vector2d, 8> sole_corners(const robot::SE3& left_foot, const SoleShape& left_sole,
                                            const robot::SE3& right_foot, const SoleShape& right_sole);

// Feet fixed: per HN frame (dt the frame period), the performer's stance (StanceDetector), the
// feet where `start` has them, both in contact, the hull of both soles, and the CoM from the
// anticipation model started at start.com. The HN head's horizontal velocity drives the model; a
// frame whose head is invalid gives it zero velocity.
BalancePlan plan_feet_fixed(const std::vector<hn::HnFrame>& hn, double dt, const RobotFeetStart& start,
                            const FeetFixedOptions& options);

// Stepping (issue 17; docs/stepping.md): plan_stepping on the HN feet, from the robot's starting
// soles and CoM (start.com_height_m the cart-table model's z_c), its frames as the IK reads them:
// the sole poses turned into foot-link poses, the contacts from the support phase, and the
// upper-body target shift. `detail`, when given, receives the stepping plan itself (stances,
// footprints, for stances.csv and footprints.csv).
//
// The shift carries the upper body with the robot: the planned CoM minus the performer's (the HN
// com, in the room's frame even on a treadmill), so the performer's upper body stands over the
// robot's CoM as it stood over the performer's. Where the footprints were shortened to the robot's
// step limits, the CoM, and with it the upper body, stays over the robot's feet; over the lead-in
// the shift follows the lead-in's CoM from frame 0's. A take without an
// HN com uses the feet's carry instead (per foot its robot footprint minus its human one, blended
// over the swings). The upper-body targets are translated, not turned.
BalancePlan plan_stepping_take(const std::vector<hn::HnFrame>& hn, double rate_hz, const RobotFeetStart& start,
                               const FootstepLimits& limits, SteppingOptions options, SteppingPlan* detail = nullptr);

}  // namespace mimic::balance
