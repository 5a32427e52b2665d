// RobotSetup: everything about the robot that one retargeting needs and that does not change from
// take to take: the kinematic model, the robot map, the task stack, the starting posture placed on
// the floor, the joint limits as vectors, the soles' shapes, and the arms' reach. Where the feet
// go during a take is the balance plan's business (src/balance/balance_plan.hpp), not the setup's. Immutable after load_robot_setup, so threads of a batch share one.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/balance/balance_plan.hpp"
#include "src/collision/self_collision.hpp"
#include "src/retarget/task_stack.hpp"
#include "src/robot/robot_map.hpp"
#include "src/robot/robot_model.hpp"

namespace mimic::retarget {

// One arm: the shoulder body (first body of the arm's chain below the chest), the wrist point,
// and the arm's length (the polyline of joint origins shoulder -> wrist at the starting posture):
// a wrist target further than that from the shoulder cannot be reached.
struct ArmReach {
    int shoulder_body = 0;
    double length_m = 0.0;
    // The limb's reach for reach-limited targets (FrameSolverOptions::limit_wrist_reach): from the
    // shoulder (glenohumeral) joint, the upper arm + forearm, what the limb below it reaches
    // stretched wherever the joints above put the shoulder. A clavicle (the character's collar) is
    // above it: the chain's whole length counts the clavicle as if it could line up with the arm,
    // which its range need not allow. A straight arm at the starting posture: shoulder_body and
    // length_m.
    int reach_body = 0;
    double reach_m = 0.0;
};

struct RobotSetup {
    robot::RobotModel model;
    robot::RobotMap map;
    TaskStack stack;           // feet fixed: the given stack, else the built-in feet_fixed
    TaskStack stepping_stack;  // stepping: the given stack, else the built-in stepping
    std::string robot;        // as given: "hrp2" or the URDF path
    std::string urdf;         // the URDF read (built-in: "samples/robots/hrp2.urdf")
    std::string map_origin;   // "built-in samples/robots/hrp2.map.json", "given FILE", "guessed ..."
    std::vector<std::string> notes;
    // A guessed map (docs/robot-map.md): true, and one short line per element of what the guess
    // chose and corrected, for `retarget` and `batch` to print.
    bool map_guessed = false;
    std::vector<std::string> map_guess;

    // The map's posture with the base placed so that the soles' midpoint is at the floor origin
    // (under the performer's feet centre, the origin of the floor frame) and the soles on z = 0.
    Eigen::VectorXd q_start;
    Eigen::VectorXd q_min, q_max, v_max;  // per joint; v_max from the URDF (5 rad/s when it gives none)
    // Per joint: the acceleration its motor can give what it swings at q_start, effort / inertia
    // (robot::joint_acceleration_limits; infinity without an effort): the IK's default
    // acceleration bound (FrameSolverOptions::max_acceleration).
    Eigen::VectorXd a_max;
    // Per joint: 1 when the joint moves none of the map's frames (grippers, fingers): it only
    // nudges the CoM, so the solver would use it as a cheap, jittery CoM actuator. Held at q_start.
    std::vector<char> locked;

    // Frames of the map's links (model frame indices).
    int head_frame = 0, chest_frame = 0, waist_frame = 0;
    int left_wrist_frame = 0, right_wrist_frame = 0;
    int left_foot_frame = 0, right_foot_frame = 0;

    // The sole rectangles in their foot link's frame (the map's sole; a guessed map's default).
    balance::SoleShape left_sole, right_sole;
    ArmReach left_arm, right_arm;

    // The robot's self-collision checker with its pairs chosen at q_start (docs/self-collision.md):
    // a prototype that each retargeting copies (a checker owns per-frame buffers). Null when the
    // URDF has no collision shapes.
    std::shared_ptr<const collision::SelfCollisionChecker> self_collision;
};

// robot: a built-in name ("hrp2") or a URDF path; the map as resolve_robot (robot_resolution.hpp)
// chooses it: map_file, the built-in one, or a guess from the link names and the geometry. stack_file empty: the built-in "feet_fixed" stack.
// Throws FormatError naming the file and what is wrong (unknown robot, a map link or posture joint
// missing from the URDF, a bad stack).
// For a guessed map: "robot map guessed from ROBOT's link names and geometry (...)" and the guess, one
// indented line per element, each line ending in a newline; empty for a given or built-in map.
// What `retarget` and `batch` print before they run, so a guess never passes unnoticed.
std::string describe_map_guess(const RobotSetup& setup);

// Where a balance plan starts: the feet's poses and the CoM at the placements in `data`
// (forward_kinematics and center_of_mass done), with the setup's soles.
balance::RobotFeetStart feet_start(const RobotSetup& setup, const robot::RobotData& data);

RobotSetup load_robot_setup(const std::string& robot, const std::string& map_file, const std::string& stack_file);

}  // namespace mimic::retarget
