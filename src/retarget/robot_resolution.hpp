// Robot resolution: from what a user types after --robot (a built-in name or a URDF path) and
// --map (a file or nothing) to the kinematic model, the URDF's names and the robot map, with where
// the map came from. `mimic robot inspect`, `retarget` and `batch` all go through resolve_robot, so
// the three agree on which map a robot gets:
//   1. --map FILE given: that file, checked against the URDF;
//   2. a built-in name (hrp2, g1, h1): its built-in map (samples/robots/<name>.map.json, compiled in);
//      a URDF whose file name is the one a built-in map was written for (g1_29dof_rev_1_0.urdf):
//      that map;
//   3. otherwise a map guessed from the link names (guess_robot_map) and fitted to the robot's
//      geometry at its reference posture (fit_map_to_geometry).
#pragma once

#include <string>
#include <vector>

#include "src/robot/robot_map.hpp"
#include "src/robot/robot_model.hpp"
#include "src/robot/urdf_summary.hpp"

namespace mimic::retarget {

// Where a robot's URDF is: a user's file, or the built-in copy of a built-in robot.
struct RobotSource {
    std::string urdf;         // a file path, or "samples/robots/hrp2.urdf" for a built-in one
    bool builtin_urdf = false;  // the URDF text is compiled into the library (`xml`)
    std::string xml;          // built-in only
    std::string builtin_map;  // the built-in map's name when one applies (by name or by file name)
};

// FormatError "ROBOT: not a URDF file nor a built-in robot (built in: g1, h1, hrp2)" for a name
// that is neither, and "ROBOT: only the map is built in: ..." for g1 and h1 given by
// name (Unitree's URDFs are not shipped).
RobotSource locate_robot(const std::string& robot);

struct ResolvedRobot {
    RobotSource source;
    robot::RobotModel model;
    robot::UrdfSummary summary;
    robot::RobotMap map;
    std::string map_origin;  // "given FILE", "built-in samples/robots/g1.map.json", "guessed ..."
    bool guessed = false;
    // A guessed map: the name guess, one line per element ("head: 'head_link' (word 'head')"); then
    // one short line per element of what the geometry set (axes, points, sole, height, posture),
    // followed by the values it changed from the name guess's defaults ("corrected: ...").
    std::vector<std::string> name_matches;
    std::vector<std::string> guess_lines;
};

// The robot and its map as the numbered rules above choose; FormatError naming the file and what is
// wrong (a map link missing from the URDF, a map the guess cannot make).
ResolvedRobot resolve_robot(const std::string& robot, const std::string& map_file);

}  // namespace mimic::retarget
