// FrameSolver::solve allocates nothing per frame (frame_solver.hpp's promise): this file replaces
// malloc with a counting one and solves 240 frames of moving targets on the built-in HRP-2 with
// the default stack (feet, CoM, head, wrists, chest, waist, head, posture), velocity box included.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "src/retarget/frame_solver.hpp"
#include "src/retarget/frame_targets.hpp"
#include "src/retarget/robot_setup.hpp"
#include "src/robot/center_of_mass.hpp"
#include "tests/malloc_counter.hpp"

namespace mimic::retarget {
namespace {

TEST(FrameSolverAllocation, SolvingFramesAllocatesNothing) {
#if !defined(MIMIC_COUNT_MALLOC)
    GTEST_SKIP() << "malloc is owned by the sanitizer in this build; run the normal build";
#endif
    const RobotSetup setup = load_robot_setup("hrp2", "", "");
    FrameSolver solver(setup);
    Eigen::VectorXd q = setup.q_start;
    solver.update(q);
    const FrameTargets start = robot_features(setup, solver.data());
    FrameTargets targets = start;
    const double dt = 1.0 / 120.0;
    // Targets of frame k: the starting features with the wrists on 2 cm circles in the sagittal
    // plane, forward and up from where they hang, and the CoM and head swaying 1 cm: reachable
    // and smooth, as a slow take's would be. (The same circles forward and down leave the arm's
    // reach from t = 0.75 s on, the elbow straight at its limit and the head and CoM held:
    // retarget_arm_reach_test.cpp.)
    auto move = [&](int k) {
        const double t = k * dt;
        const Eigen::Vector3d circle(0.02 * std::sin(2.0 * t), 0.0, 0.02 * (1.0 - std::cos(2.0 * t)));
        targets.left_wrist.p = start.left_wrist.p + circle;
        targets.right_wrist.p = start.right_wrist.p + circle;
        targets.com = start.com + Eigen::Vector2d(0.0, 0.01 * std::sin(t));
        targets.head_position = start.head_position + Eigen::Vector3d(0.0, 0.01 * std::sin(t), 0.0);
    };
    int iterations = 0;
    for (int k = 0; k < 10; ++k) move(k), iterations += solver.solve(targets, dt, q).iterations;  // warm-up
    const long before = g_allocations.load();
    double worst_wrist = 0.0;  // m, either wrist, any frame (features are fixed-size: no allocation)
    for (int k = 10; k < 250; ++k) {
        move(k);
        iterations += solver.solve(targets, dt, q).iterations;
        const FrameTargets reached = robot_features(setup, solver.data());
        worst_wrist = std::max({worst_wrist, (reached.left_wrist.p - targets.left_wrist.p).norm(),
                                (reached.right_wrist.p - targets.right_wrist.p).norm()});
    }
    const long allocations = g_allocations.load() - before;
    EXPECT_EQ(allocations, 0);
    EXPECT_GT(iterations, 240);  // the solver did work: at least one iteration per frame
    EXPECT_TRUE(q.allFinite());
    // And it tracked: the wrists on their circles within a millimetre on every frame.
    EXPECT_LT(worst_wrist, 1e-3);
}

// The same with reach-limited wrist targets (FrameSolverOptions::limit_wrist_reach), the left
// wrist's circle 0.5 m in front of the hand, out of the arm's reach: the limit is on at every frame
// and allocates nothing either.
TEST(FrameSolverAllocation, ReachLimitedWristsAllocateNothing) {
#if !defined(MIMIC_COUNT_MALLOC)
    GTEST_SKIP() << "malloc is owned by the sanitizer in this build; run the normal build";
#endif
    const RobotSetup setup = load_robot_setup("hrp2", "", "");
    FrameSolverOptions options;
    options.limit_wrist_reach = true;
    FrameSolver solver(setup, options);
    Eigen::VectorXd q = setup.q_start;
    solver.update(q);
    const FrameTargets start = robot_features(setup, solver.data());
    FrameTargets targets = start;
    const double dt = 1.0 / 120.0;
    auto move = [&](int k) {
        const double t = k * dt;
        const Eigen::Vector3d circle(0.02 * std::sin(2.0 * t), 0.0, 0.02 * (1.0 - std::cos(2.0 * t)));
        targets.left_wrist.p = start.left_wrist.p + circle + Eigen::Vector3d(0.5, 0.0, 0.0);
        targets.right_wrist.p = start.right_wrist.p + circle;
    };
    for (int k = 0; k < 10; ++k) move(k), solver.solve(targets, dt, q);  // warm-up
    const long before = g_allocations.load();
    int limited = 0;
    for (int k = 10; k < 250; ++k) {
        move(k);
        limited += solver.solve(targets, dt, q).left_reach_limited;
    }
    EXPECT_EQ(g_allocations.load() - before, 0);
    EXPECT_EQ(limited, 240);
    EXPECT_TRUE(q.allFinite());
}

}  // namespace
}  // namespace mimic::retarget
