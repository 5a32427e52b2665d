// RobotMotion: a robot trajectory sampled at a fixed rate (DESIGN.md "RobotMotion"): times, the
// floating-base pose and the joint positions per frame, with the joint names.
// Configuration layout per frame (robot_model.hpp): base x y z (m), base quaternion qw qx qy qz,
// then the joints in `joint_names` order (rad or m).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace mimic {

struct RobotMotion {
    std::string robot;                     // robot name
    double rate_hz = 0.0;
    std::vector<std::string> joint_names;
    std::vector<double> times;             // s, one per frame
    Eigen::MatrixXd q;                     // (7 + joints) x frames

    std::size_t frame_count() const { return times.size(); }
};

}  // namespace mimic
