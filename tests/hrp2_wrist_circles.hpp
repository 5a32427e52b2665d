// The built-in HRP-2 at half-sitting under a FrameSolver with the default stack, its wrists'
// targets on 2 cm circles in the sagittal plane, forward and up from where they hang: smooth,
// reachable targets, as a slow take's would be (the same circles forward and down leave the arm's
// reach: retarget_arm_reach_test.cpp). Offsets move the circles elsewhere. Shared by the frame
// solver's allocation test and the reach-limit test.
#pragma once

#include <algorithm>
#include <cmath>

#include "src/retarget/frame_solver.hpp"
#include "src/retarget/frame_targets.hpp"
#include "src/retarget/robot_setup.hpp"

namespace mimic::test {

struct Hrp2WristCircles {
    static constexpr double dt = 1.0 / 120.0;
    retarget::RobotSetup setup = retarget::load_robot_setup("hrp2", "", "");
    retarget::FrameSolver solver;
    Eigen::VectorXd q;
    retarget::FrameTargets start, targets;  // the starting posture's features, and frame k's targets

    explicit Hrp2WristCircles(const retarget::FrameSolverOptions& options = {}) : solver(setup, options), q(setup.q_start) {
        solver.update(q);
        start = retarget::robot_features(setup, solver.data());
        targets = start;
    }

    // Frame k's wrist targets: the circles plus the offsets.
    void place_wrists(int k, const Eigen::Vector3d& left_offset = Eigen::Vector3d::Zero(),
                      const Eigen::Vector3d& right_offset = Eigen::Vector3d::Zero()) {
        const double t = k * dt;
        const Eigen::Vector3d circle(0.02 * std::sin(2.0 * t), 0.0, 0.02 * (1.0 - std::cos(2.0 * t)));
        targets.left_wrist.p = start.left_wrist.p + circle + left_offset;
        targets.right_wrist.p = start.right_wrist.p + circle + right_offset;
    }

    // Either wrist's distance to its target after the last solve (m; fixed-size, no allocation).
    double worst_wrist_error() const {
        const retarget::FrameTargets reached = retarget::robot_features(setup, solver.data());
        return std::max((reached.left_wrist.p - targets.left_wrist.p).norm(),
                        (reached.right_wrist.p - targets.right_wrist.p).norm());
    }
};

}  // namespace mimic::test
