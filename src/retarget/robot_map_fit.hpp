// fit_map_to_geometry: completes a robot map guessed from link names (guess_robot_map) with what
// the robot's geometry says at its reference posture, instead of assuming conventions from names.
//
// The robot's own frame first: up from the feet (midpoint of the foot links) to the head, left from
// the right foot to the left one (made perpendicular to up), forward = left x up. Then, per element:
//   waist, chest, head  `forward`: the forward direction in the link's frame (snapped to the link
//                       axis within 10 deg, so a robot built with x forward keeps [1, 0, 0]);
//   head point          the centre of the head body's geometry within 0.13 height of its top
//                       (a human head is about an eighth of the stature);
//   height              the sole plane to the highest point of the head body's geometry;
//   wrists              `forearm` from the elbow joint to the wrist point, `arm_normal` from the
//                       shoulder-elbow-wrist plane as the HN model defines it (eq. 3.1: a forward
//                       bend gives a normal to the right), in the wrist frame; among the frames
//                       fixed to the wrist's body the one whose axes fit these directions best (a
//                       sensor frame turned 90 deg about the forearm loses to the hand's own frame);
//                       an arm without a hand gets its wrist point 0.8 of the way along its last
//                       link's geometry;
//   feet                the sole plane from the foot body's lowest collision geometry (visual
//                       meshes without one), the sole origin under the ankle, the support rectangle
//                       over the geometry within 1 cm of that plane (in the foot link's x and y);
//                       the toes' direction (heel to toe) is checked against forward;
//   posture             knees bent 0.45 rad with the hip and ankle pitch joints keeping the sole
//                       flat and the ankle under the hip, when each leg has three pitch joints;
//                       an elbow bent more than 45 deg at q = 0 (G1, H1: 90) opened to 30 deg, a
//                       performer's hanging arm;
//   step limits         from the leg length (0.42 of it for a step, 0.15 for a lift) and the
//                       distance between the feet (0.6 to 1.6 times it), as G1's and H1's maps.
//
// Every line says what was set and from what; `corrections` names each value the geometry changed
// from the name guess's default (a wrist axis, a frame, a forward axis).
#pragma once

#include <string>
#include <vector>

#include "src/robot/robot_map_guess.hpp"
#include "src/robot/robot_model.hpp"

namespace mimic::retarget {

struct MapFit {
    std::vector<std::string> lines;        // one short line per element
    std::vector<std::string> corrections;  // "left_wrist.forearm [0, 0, -1] -> [1, 0, 0] (...)"
};

// Fits guess.map in place. FormatError "URDF: cannot guess the robot map: ..." when the geometry
// leaves an element undefined (the feet at the same place, no geometry under a foot).
MapFit fit_map_to_geometry(robot::RobotMapGuess& guess, const robot::RobotModel& model, const robot::UrdfSummary& urdf);

}  // namespace mimic::retarget
