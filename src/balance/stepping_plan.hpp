// The stepping plan of a whole take in one call (issue 17, items 1-4): stances -> footprints
// (placed and made feasible) -> planned feet -> ZMP reference -> CoM, and per frame what the IK
// and the metrics read. Pure: plain per-frame data in, plain data out; no files.
//
// The robot footprints are the human ones carried by the rigid map that puts the human's first two
// footprints (their middle, their mean yaw) onto the robot's starting soles, plus per-foot lateral
// and yaw offsets (placement_from_start, footprints.hpp): a take that starts with both feet side
// by side starts exactly on the robot's soles; one that starts mid-walk keeps the human's
// fore-aft stagger, made feasible like any step. The HN is already scaled to the robot's height.
//
// On a treadmill take (StancePhases::floor_velocity non-zero) everything is planned in the belt's
// frame: the HN upper body must be moved by the same − v t to stay with the feet.
//
// The CoM: ComMethod::preview (Kajita's preview servo, preview_control.hpp) by default, the exact
// boundary-value solution (cart_table_exact.hpp) on request. Why the preview ships, with the
// figures measured in balance_preview_control_test and balance_stepping_plan_test (see
// docs/stepping.md): both CoMs agree to about a millimetre and both ZMPs stay within a few mm of
// the reference, well inside the 5 mm RMS; the preview is the method the thesis, hrpsys
// and jrl-walkgen use and the one the coming two-stage dynamics filter reuses on the ZMP error
// (REFERENCE section 6), its CoM has a continuous acceleration (jerk input) where the exact one
// takes the reference's kinks as kinks of the acceleration, and it starts from the robot's actual
// CoM (initial state) where the exact solution must start on the reference. The exact solution
// is computed beside it on every plan as its check (SteppingPlan::com_other_method_max_m).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/balance/footprints.hpp"
#include "src/balance/preview_control.hpp"
#include "src/balance/stance_phases.hpp"
#include "src/balance/swing_foot.hpp"
#include "src/balance/zmp_reference.hpp"

namespace mimic::balance {

enum class ComMethod : std::uint8_t { preview, exact };

struct RobotFeet {
    Eigen::Vector3d left_start = Eigen::Vector3d(0.0, 0.095, 0.0);   // sole frame x, y (m), yaw (rad)
    Eigen::Vector3d right_start = Eigen::Vector3d(0.0, -0.095, 0.0);
    SoleRectangle sole;
};

struct SteppingOptions {
    StancePhaseOptions stances;
    SwingOptions swing;
    ZmpReferenceOptions zmp;
    PreviewOptions preview;       // preview.com_height_m = z_c
    ComMethod com_method = ComMethod::preview;
    std::optional<Eigen::Vector2d> com_start;  // the robot's CoM (x, y) at the start; none: the reference's
    // A standing lead-in before the first frame, over which the CoM starts from rest: a take may
    // start mid-walk (the shared OpenSim walk lifts a foot 0.15 s in), and no CoM at rest can
    // reach a foot that soon. The preview's horizon (1.6 s) by default, so that the first change
    // of the reference is out of sight when the CoM starts. The CoM at frame 0 may then be
    // moving; the lead-in frames (feet at their first poses) are in SteppingPlan::lead_in, for a
    // pipeline that plays them first. 0: none (the CoM starts at rest at frame 0).
    double lead_in_s = 1.6;
};

// The convex hull of the soles in contact, counter-clockwise, at most 8 corners.
struct SupportPolygon {
    std::array<Eigen::Vector2d, 8> corner{};
    std::uint8_t count = 0;
};

struct SteppingFrame {
    SupportPhase phase = SupportPhase::double_support;
    BasicSegment segment = BasicSegment::start_end;
    FootPose left, right;
    SupportPolygon support;
    Eigen::Vector2d zmp_ref = Eigen::Vector2d::Zero();
    Eigen::Vector2d com = Eigen::Vector2d::Zero();
    Eigen::Vector2d com_velocity = Eigen::Vector2d::Zero();
    Eigen::Vector2d zmp = Eigen::Vector2d::Zero();  // the cart-table ZMP of the planned CoM
};

struct SteppingPlan {
    double rate_hz = 0.0;
    StancePhases phases;
    FootprintPlacement placement;         // human footprints -> robot (footprints.hpp)
    std::vector<Footprint> footprints;
    std::vector<SteppingFrame> frames;
    std::vector<SteppingFrame> lead_in;       // SteppingOptions::lead_in_s of standing before frames[0]
    std::vector<std::string> notes;       // bridging, adjustments ("footprint 3 (left): ...")
    std::size_t steps = 0;                // footprints after each foot's first
    std::size_t footprints_adjusted = 0;
    double zmp_tracking_rms_m = 0.0;      // cart-table ZMP against the reference, over `frames`
    double zmp_tracking_max_m = 0.0;
    double com_other_method_max_m = 0.0;  // largest |CoM - CoM of the other ComMethod|
};

// The whole plan. left/right: the HN feet per frame (foot_samples_from_hn), rate_hz the capture's.
SteppingPlan plan_stepping(const FootSamples& left, const FootSamples& right, double rate_hz, const RobotFeet& feet,
                           const FootstepLimits& limits, const SteppingOptions& options = {});

// The support polygon of the given soles (poses x, y, yaw of the sole frames), either may be
// left out; no allocation.
SupportPolygon support_polygon(const FootPose* left, const FootPose* right, const SoleRectangle& sole);

}  // namespace mimic::balance
