// Planned feet (issue 17, item 3; thesis 5.1.2; REFERENCE section 6): a stance foot stays exactly
// on its footprint; a swing foot goes from its lift footprint to its landing footprint along
//   - horizontally: the projected human foot path, normalised so that it starts exactly at the
//     lift footprint and ends exactly at the landing one: p(σ) = h(σ) + (A - h(0))(1 - σ) +
//     (B - h(1)) σ, h the human path over the swing (linear between frames) at the share σ of
//     its duration, and σ = s(τ) the minimum-jerk time warp, so the velocity is zero at lift and
//     landing whatever the human's speed was there (the path's shape is the human's, its timing
//     starts and ends at rest);
//   - height (of the sole above the floor): two minimum-jerk pieces 0 -> h -> 0, the apex at
//     mid-swing, h = the human foot's highest rise above its floor level in that swing, clamped to
//     [min_height_m, max_height_m] (the thesis: "predefined height ... as a function of the moving
//     foot height, taking into account the maximal height the robot can attain");
//   - yaw: minimum jerk from the lift yaw to the landing yaw (the shorter way round).
// Minimum jerk, rest to rest: s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = t/T (Flash and Hogan 1985); its peak
// rate is s'(1/2) = 1.875, so the peak speed of a move Δ over T is 1.875 Δ/T.
//
// Time: a swing spans from the last stance frame of the lift footprint (τ = 0, e - 1) to the first
// stance frame of the landing footprint (τ = 1, b), so the frames in between are strictly inside.
// Before a foot's first footprint and after its last the foot stays on that footprint (the robot
// starts and ends standing); a foot with no footprint stays at its fallback pose.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "src/balance/footprints.hpp"

namespace mimic::balance {

// x, y (m, floor frame), z (m, sole above the floor), yaw (rad).
struct FootPose {
    double x = 0.0, y = 0.0, z = 0.0, yaw = 0.0;
};

// s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ and its derivative ds/dτ, τ clamped to [0, 1].
double minimum_jerk(double tau);
double minimum_jerk_rate(double tau);

struct SwingOptions {
    double max_height_m = 0.10;  // robot limit (StepLimits::max_height in the robot map)
    double min_height_m = 0.02;  // clearance even when the human shuffles
};

// One swing: poses at the frames lift_frame+1 .. land_frame-1 written to out[0 ..], where
// lift_frame = lift.end_frame - 1, land_frame = land.begin_frame. human_xy: the human foot path
// for frames lift_frame .. land_frame (land_frame - lift_frame + 1 samples), the human foot's
// height above its floor level over the same frames in human_height (may be empty: height =
// max_height_m). The human path is taken in the robot's place by the footprints' offsets through
// the normalisation above.
void plan_swing(const Footprint& lift, const Footprint& land, const Eigen::Vector2d* human_xy,
                const double* human_height, const SwingOptions& options, FootPose* out);

// The pose of one foot at every frame of the take: stances on their footprints (constant), swings
// planned by plan_swing between consecutive footprints of that foot. human: held positions of the
// HN foot per frame; floor_z: the foot's floor level (StancePhases); fallback: the pose of a foot
// without footprints.
std::vector<FootPose> foot_trajectory(const std::vector<Footprint>& footprints, Foot foot,
                                      const std::vector<Eigen::Vector3d>& human, double floor_z,
                                      const SwingOptions& options, const FootPose& fallback = {});

}  // namespace mimic::balance
