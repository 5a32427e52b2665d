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
#include "tests/hrp2_wrist_circles.hpp"
#include "tests/malloc_counter.hpp"

namespace mimic::retarget {
namespace {

TEST(FrameSolverAllocation, SolvingFramesAllocatesNothing) {
#if !defined(MIMIC_COUNT_MALLOC)
    GTEST_SKIP() << "malloc is owned by the sanitizer in this build; run the normal build";
#endif
    test::Hrp2WristCircles scene;
    FrameTargets& targets = scene.targets;
    // Frame k: the wrists on their circles (tests/hrp2_wrist_circles.hpp), and the CoM and head
    // swaying 1 cm.
    auto move = [&](int k) {
        const double t = k * scene.dt;
        scene.place_wrists(k);
        targets.com = scene.start.com + Eigen::Vector2d(0.0, 0.01 * std::sin(t));
        targets.head_position = scene.start.head_position + Eigen::Vector3d(0.0, 0.01 * std::sin(t), 0.0);
    };
    int iterations = 0;
    for (int k = 0; k < 10; ++k) move(k), iterations += scene.solver.solve(targets, scene.dt, scene.q).iterations;  // warm-up
    const long before = g_allocations.load();
    double worst_wrist = 0.0;  // m, either wrist, any frame
    for (int k = 10; k < 250; ++k) {
        move(k);
        iterations += scene.solver.solve(targets, scene.dt, scene.q).iterations;
        worst_wrist = std::max(worst_wrist, scene.worst_wrist_error());
    }
    const long allocations = g_allocations.load() - before;
    EXPECT_EQ(allocations, 0);
    EXPECT_GT(iterations, 240);  // the solver did work: at least one iteration per frame
    EXPECT_TRUE(scene.q.allFinite());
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
    FrameSolverOptions options;
    options.limit_wrist_reach = true;
    test::Hrp2WristCircles scene(options);
    auto move = [&](int k) { scene.place_wrists(k, Eigen::Vector3d(0.5, 0.0, 0.0)); };
    for (int k = 0; k < 10; ++k) move(k), scene.solver.solve(scene.targets, scene.dt, scene.q);  // warm-up
    const long before = g_allocations.load();
    int limited = 0;
    for (int k = 10; k < 250; ++k) {
        move(k);
        limited += scene.solver.solve(scene.targets, scene.dt, scene.q).left_reach_limited;
    }
    EXPECT_EQ(g_allocations.load() - before, 0);
    EXPECT_EQ(limited, 240);
    EXPECT_TRUE(scene.q.allFinite());
}

// Self-collision avoidance (FrameSolverOptions::avoid_self_collision), the wrists' circles moved
// 0.2 m in towards the chest so that arm and trunk proxies come within the influence distance and
// the distance rows switch on: still nothing allocated.
TEST(FrameSolverAllocation, SelfCollisionAvoidanceAllocatesNothing) {
#if !defined(MIMIC_COUNT_MALLOC)
    GTEST_SKIP() << "malloc is owned by the sanitizer in this build; run the normal build";
#endif
    FrameSolverOptions options;
    options.avoid_self_collision = true;
    test::Hrp2WristCircles scene(options);
    auto move = [&](int k) { scene.place_wrists(k, Eigen::Vector3d(-0.2, 0.0, 0.0)); };
    for (int k = 0; k < 10; ++k) move(k), scene.solver.solve(scene.targets, scene.dt, scene.q);  // warm-up
    const long before = g_allocations.load();
    int frames_with_rows = 0;
    for (int k = 10; k < 250; ++k) {
        move(k);
        frames_with_rows += scene.solver.solve(scene.targets, scene.dt, scene.q).collision_rows > 0;
    }
    EXPECT_EQ(g_allocations.load() - before, 0);
    EXPECT_GT(frames_with_rows, 0);  // the rows did switch on
    EXPECT_TRUE(scene.q.allFinite());
}

}  // namespace
}  // namespace mimic::retarget
