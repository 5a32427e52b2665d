// RobotMap: which link or frame of a robot carries each HN element (head, chest, waist, wrists,
// feet and their soles), the robot's height, its step limits and the posture to start from.
// The file format is docs/robot-map.md; built-in maps live in samples/robots/<name>.map.json.
//
// Frames: an element is a point `offset` (m) in the frame of URDF link `link`. Directions are unit
// vectors in that link frame. Angles in radians.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "src/robot/urdf_summary.hpp"

namespace mimic::robot {

// Head, chest or waist: the HN orientation vector (head forward, chest normal, waist forward) is
// matched to `forward`, the link's forward direction in its own frame (x on most robots).
struct BodyElement {
    std::string link;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    Eigen::Vector3d forward = Eigen::Vector3d::UnitX();
};

// A wrist: the 6D wrist task aligns R = [N x V, N, V] of the capture (thesis eq. 4.14, V elbow ->
// wrist, N the arm-plane normal) with the link axes `arm_normal` (N) and `forearm` (V).
struct WristElement {
    std::string link;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    Eigen::Vector3d forearm = -Eigen::Vector3d::UnitZ();
    Eigen::Vector3d arm_normal = Eigen::Vector3d::UnitY();
};

// The sole: a frame on the sole plane (z = sole normal, x = foot forward) given either as a URDF
// frame fixed to the foot link or as an offset from the foot link, and the support rectangle in
// that frame (centre, length along x, width along y) for the support polygon.
struct SoleGeometry {
    std::string frame;                                   // empty: use `offset`
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();    // sole origin in the foot link frame
    double length = 0.0;                                 // m; 0 when not known (a guess)
    double width = 0.0;
    Eigen::Vector2d center = Eigen::Vector2d::Zero();    // rectangle centre in the sole frame
};

struct FootElement {
    std::string link;  // the ankle link (the last link of the leg)
    SoleGeometry sole;
};

struct StepLimits {
    double max_length = 0.0;  // m, longest step along the stance foot's x axis
    double max_width = 0.0;   // m, largest lateral distance between the two sole centres
    double min_width = 0.0;   // m, smallest lateral distance (feet must not collide)
    double max_height = 0.0;  // m, highest swing-foot lift (and step up or down)
};

struct RobotMap {
    std::string file;     // the map file, for messages
    std::string robot;    // its name, e.g. "hrp2"
    std::string urdf;     // URDF file the map was written for, relative to the map; may be empty
    double height = 0.0;  // m, sole to top of head standing straight; captures are scaled to it

    BodyElement head, chest, waist;
    WristElement left_wrist, right_wrist;
    FootElement left_foot, right_foot;
    StepLimits step_limits;

    // Starting posture, joint name -> angle (rad), sorted by joint name; joints not named start
    // at 0. `posture_file`/`posture_key` say where it was read from (for messages).
    std::vector<std::pair<std::string, double>> posture;
    std::string posture_file;
    std::string posture_key;
};

// Reads and checks the form of a map (types, ranges, required keys); FormatError
// "FILE: key 'K': expected E, V is not one" on the first problem.
RobotMap read_robot_map(const std::string& path);
// The same for a parsed document; `path` names it and locates a posture file beside it.
RobotMap parse_robot_map(const nlohmann::json& document, const std::string& path);
// Checks the map's names against the URDF: every link exists, each sole frame is fixed to its
// foot link, every posture joint moves and its angle is within the joint's range.
void check_robot_map(const RobotMap& map, const UrdfSummary& urdf);
// read_robot_map + check_robot_map.
RobotMap load_robot_map(const std::string& path, const UrdfSummary& urdf);

// The map as a map file holds it (docs/robot-map.md), the posture inline: parse_robot_map reads it
// back to the same map. `mimic robot inspect --write-map` saves a guess this way for editing.
nlohmann::json robot_map_to_json(const RobotMap& map);

// The URDF path named by the map, resolved against the map's folder; empty when the map names none.
std::string robot_map_urdf_path(const RobotMap& map);
// samples/robots/<name>.map.json of the source tree (built-in robots: hrp2, g1, h1).
std::string builtin_robot_map_path(const std::string& name);
// The built-in map `name` from the samples compiled into the library (no data folder needed);
// its posture file is read from there too. Messages name "samples/robots/<name>.map.json".
// FormatError "NAME: no built-in robot map of that name (built in: g1, h1, hrp2)".
RobotMap builtin_robot_map(const std::string& name);

}  // namespace mimic::robot
