// guess_robot_map: a first robot map for an unknown humanoid, from its URDF link names alone.
//
// Names are cut into words ("left_wrist_yaw_link" -> left wrist yaw link, "LARM_WRIST" -> l arm
// wrist, "LeftHand" -> left hand). Per HN element (first pattern with a match wins):
//   waist        pelvis | base | waist, the link nearest the root; else the root link
//   chest        torso | chest | trunk | thorax, the deepest
//   head         head | neck, the deepest; else the chest link (the head rides on the torso)
//   wrist (side) wrist | hand | palm, the deepest; else the end of the arm chain
//                (elbow | forearm | arm | shoulder)
//   foot (side)  ankle | foot, the deepest; else the link carrying a "sole" frame; else the end of
//                the leg chain (knee | shank | leg | thigh | hip)
// Side words: left | l | l<part> (lleg, larm) and right | r | r<part>. "Deepest" counts moving
// joints from the root; between links at the same depth the body wins over a frame fixed to it.
// Finger, sensor and camera links are never chosen. A link named like "sole" on a side becomes
// that foot's sole frame. Offsets, directions, sole size, height, step limits and posture are not
// guessed from names (they stay at their defaults or zero): fit_map_to_geometry
// (src/retarget/robot_map_fit.hpp) sets them from the robot's geometry.
#pragma once

#include <string>
#include <vector>

#include "src/robot/robot_map.hpp"
#include "src/robot/urdf_summary.hpp"

namespace mimic::robot {

struct RobotMapGuess {
    RobotMap map;                  // links (and sole frames) filled in; the rest as documented above
    std::vector<std::string> matches;  // one line per element: "head: 'head_link' (word 'head')"
    // Which elements came from a fallback rather than their own word: the head on the chest link,
    // a wrist at the end of the arm chain (an arm without a hand). Their points need an offset,
    // which fit_map_to_geometry (src/retarget/robot_map_fit.hpp) finds from the geometry.
    bool head_on_chest = false;
    bool left_wrist_at_arm_end = false, right_wrist_at_arm_end = false;
};

// FormatError "URDF: cannot guess the robot map: no link for 'left_wrist' (...)" naming every
// element that neither its patterns nor its fallback could place.
RobotMapGuess guess_robot_map(const UrdfSummary& urdf);

// The words of a link name, lower case, as used by the guess.
std::vector<std::string> link_name_words(const std::string& name);

}  // namespace mimic::robot
