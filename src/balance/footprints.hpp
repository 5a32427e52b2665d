// Footprints: one per stance of each foot (issue 17, item 2; thesis 5.1.2 "only the footprints of
// the human motion are planned, in fact a scaled version of them"), placed for the robot and made
// feasible for it, every adjustment said in words.
//
// Human footprint: the mean of the HN foot position (x, y) over the stance and the yaw of the mean
// of its forward vectors. The HN is already scaled to the robot's height, so the robot footprint
// is the human one carried rigidly into the robot's frame (FootprintPlacement::human_to_robot: a
// rotation and translation common to both feet, so the human's gait, stagger and turns are kept)
// plus each foot's offset from the HN foot (dx, dy, dyaw; an input), dx, dy expressed in the
// robot footprint's frame (its yaw after dyaw) so that it turns with the foot: e.g. the robot's sole lies 0.5 cm further out than
// the HN foot and without the performer's 10 deg of toe-out. Positions are the robot's sole frame
// origins (the sole rectangle's centre is `SoleRectangle::center` ahead of it, in the foot frame).
//
// Feasibility, in time order (footprints sorted by their first frame), each landing footprint
// against the support foot's footprint it lands beside (the other foot's latest footprint that
// started before it), in that support footprint's frame (x its forward, y to its left):
//   1. yaw: |yaw - yaw_support| <= max_yaw_change_rad (the hip-yaw range between the legs);
//   2. step length: -max_backward_m <= x <= max_forward_m;
//   3. width: min_width_m <= |y| <= max_width_m on the foot's own side (a left foot lands at
//      y > 0 of a right support; a crossing foot is put back on its side);
//   4. no overlap: the two sole rectangles (with their yaws) must not intersect, else the landing
//      foot is pushed outwards (its side) by 1 mm steps until they do not.
// Clamping moves the footprint to the nearest feasible value and keeps what the limits allow of
// the human's; later footprints are checked against the adjusted ones. The first footprint (index
// 0) is the anchor: nothing to check it against; the other foot's first footprint is checked
// against it like any other (a take that starts mid-walk starts with the feet apart).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/balance/stance_phases.hpp"

namespace mimic::balance {

// Limits of a step, measured in the support foot's sole frame. The named defaults are estimates,
// not the makers' specifications:
//  - HRP-2: hrpsys-base's GaitGenerator (AutoBalancer) keeps a foot's step within about 0.25-0.30
//    m forward; HRP-2's default leg separation is 0.19 m (sole centres, half-sitting), its soles
//    0.24 x 0.136 m (samples/robots/hrp2.map.json), so soles touch below 0.136 m; hip yaw -45..30
//    deg (REFERENCE section 9) bounds the yaw between the feet, we keep 30 deg.
//  - G1: 1.32 m tall, hip pitch joints at y +-0.064 m in g1_29dof_rev_1_0.urdf (the feet stand a
//    little wider), soles 0.17 x 0.05 m: min width 0.14 m, steps 0.30 m as g1.map.json says.
//  - H1: 1.80 m, hip yaw joints at y +-0.0875 m in h1.urdf, blade soles 0.30 x 0.03 m: min width
//    0.30 m and 0.40 m steps as h1.map.json says.
// Backward steps are half the forward ones and the yaw change 30 deg for all three (the walking
// controllers' usual turn per step; the hip yaw ranges allow more). Estimates all.
struct FootstepLimits {
    double max_forward_m = 0.30;
    double max_backward_m = 0.15;
    double min_width_m = 0.16;
    double max_width_m = 0.35;
    double max_yaw_change_rad = 0.5236;  // 30 deg
};

inline constexpr FootstepLimits kHrp2FootstepLimits{0.30, 0.15, 0.16, 0.35, 0.5236};
inline constexpr FootstepLimits kG1FootstepLimits{0.30, 0.15, 0.14, 0.40, 0.5236};
inline constexpr FootstepLimits kH1FootstepLimits{0.40, 0.20, 0.30, 0.55, 0.5236};

// The sole's support rectangle in the foot's sole frame (x forward): length along x, width along
// y, centre offset from the sole frame origin.
struct SoleRectangle {
    double length = 0.24;
    double width = 0.136;
    Eigen::Vector2d center = Eigen::Vector2d(0.015, 0.0);
};

inline const SoleRectangle kHrp2Sole{0.24, 0.136, Eigen::Vector2d(0.015, 0.0)};  // hrp2.map.json
inline const SoleRectangle kG1Sole{0.17, 0.05, Eigen::Vector2d(0.035, 0.0)};     // g1.map.json
inline const SoleRectangle kH1Sole{0.30, 0.03, Eigen::Vector2d(0.05, 0.0)};      // h1.map.json

struct Footprint {
    std::size_t index = 0;                  // in time order
    Foot foot = Foot::left;
    std::size_t begin_frame = 0, end_frame = 0;  // the stance, frames [begin, end)
    double start_time = 0.0, end_time = 0.0;     // s: begin_frame / rate, end_frame / rate
    Eigen::Vector3d human = Eigen::Vector3d::Zero();  // x, y (m), yaw (rad)
    Eigen::Vector3d robot = Eigen::Vector3d::Zero();  // x, y (m), yaw (rad), feasible
    std::string adjusted;                   // empty: placed as the human's; else what and why
};

// How the human footprints are placed for the robot: robot = T(human) ⊕ offset, T the rigid map
// p -> R(θ) p + t, yaw -> yaw + θ with human_to_robot = (t_x, t_y, θ), then the offset: yaw + dyaw,
// and (dx, dy) in the frame of that yaw.
struct FootprintPlacement {
    Eigen::Vector3d human_to_robot = Eigen::Vector3d::Zero();
    Eigen::Vector3d left_offset = Eigen::Vector3d::Zero();
    Eigen::Vector3d right_offset = Eigen::Vector3d::Zero();
};

// The placement that maps the human's first two footprints (their middle and mean yaw) onto the
// robot's starting soles (x, y, yaw), with per-foot offsets that keep only the lateral and yaw
// differences (the fore-aft stagger of a take that starts mid-walk stays the human's).
FootprintPlacement placement_from_start(const Eigen::Vector3d& human_left, const Eigen::Vector3d& human_right,
                                        const Eigen::Vector3d& robot_left, const Eigen::Vector3d& robot_right);

// robot = T(human) ⊕ offset (see FootprintPlacement).
Eigen::Vector3d place_footprint(const Eigen::Vector3d& human, Foot foot, const FootprintPlacement& placement);

// The human footprints of both feet from the (bridged) contact intervals, sorted by first frame
// (left first on a tie), placed for the robot, not yet made feasible. positions: held foot
// positions per frame (ground_positions); forward: per frame (zero vectors are skipped).
std::vector<Footprint> human_footprints(const StancePhases& phases, const std::vector<Eigen::Vector3d>& left_positions,
                                        const std::vector<Eigen::Vector2d>& left_forward,
                                        const std::vector<Eigen::Vector3d>& right_positions,
                                        const std::vector<Eigen::Vector2d>& right_forward,
                                        const FootprintPlacement& placement = {});

// Makes the robot footprints feasible in place (see the header comment); returns how many were
// adjusted. Each adjustment is written in Footprint::adjusted.
std::size_t make_feasible(std::vector<Footprint>& footprints, const FootstepLimits& limits, const SoleRectangle& sole);

// Whether two sole rectangles at poses a and b (x, y, yaw of the sole frame) intersect
// (separating-axis test on the four edge normals).
bool soles_overlap(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const SoleRectangle& sole);

// Wraps an angle to (-pi, pi].
double wrap_angle(double a);

// DIR/footprints.csv: index,foot,start_time,end_time,human_x,human_y,human_yaw,robot_x,robot_y,
// robot_yaw,adjusted (yaw in rad; the text quoted).
void write_footprints_csv(const std::string& path, const std::vector<Footprint>& footprints);

}  // namespace mimic::balance
