// Reach-limited wrist targets (src/retarget/reach_limit.hpp, FrameSolverOptions::limit_wrist_reach):
// the saturation itself, and on the built-in HRP-2 a wrist target out of the arm's reach, which
// without the limit bends the trunk for the centimetres the arm cannot close.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "src/retarget/frame_solver.hpp"
#include "src/retarget/frame_targets.hpp"
#include "src/retarget/reach_limit.hpp"
#include "tests/hrp2_wrist_circles.hpp"

namespace mimic::retarget {
namespace {

constexpr double kPi = std::numbers::pi;

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / kPi;
}

TEST(ReachLimit, NearTargetsAreUntouchedAndFarOnesApproachTheReachWithoutAKink) {
    const double r = 0.5, b = 0.02;
    EXPECT_EQ(reach_limited_distance(0.3, r, b), 0.3);
    EXPECT_EQ(reach_limited_distance(r - b, r, b), r - b);
    // Slope 1 on both sides of r - b: the aimed point has no kink where the limit starts.
    const double h = 1e-6;
    EXPECT_NEAR((reach_limited_distance(r - b + h, r, b) - (r - b)) / h, 1.0, 1e-4);
    // At the reach itself the aim is b / e inside it; far beyond, it tends to the reach from below.
    EXPECT_NEAR(reach_limited_distance(r, r, b), r - b / std::exp(1.0), 1e-12);
    EXPECT_NEAR(reach_limited_distance(0.6, r, b), r - b * std::exp(-6.0), 1e-12);
    EXPECT_LT(reach_limited_distance(0.6, r, b), r);
    EXPECT_EQ(reach_limited_distance(2.0, r, b), r);  // b exp(-75) is below r's last digit
    // Increasing: a target moving out moves the aimed point out.
    double last = 0.0;
    for (double d = 0.0; d < 1.0; d += 1e-3) {
        const double f = reach_limited_distance(d, r, b);
        EXPECT_GT(f, last - 1e-15) << d;
        EXPECT_LE(f, d + 1e-15) << d;
        last = f;
    }
    // The point keeps the direction from the shoulder.
    const Eigen::Vector3d shoulder(0.1, 0.2, 1.3), target = shoulder + Eigen::Vector3d(0.0, 0.6, -0.8);  // 1 m away
    const Eigen::Vector3d aimed = reach_limited_target(target, shoulder, r, b);
    EXPECT_NEAR((aimed - shoulder).norm(), reach_limited_distance(1.0, r, b), 1e-12);
    EXPECT_NEAR(angle_deg(aimed - shoulder, target - shoulder), 0.0, 1e-6);
    // No arm (reach 0) or a target on the shoulder: unchanged.
    EXPECT_EQ(reach_limited_target(target, shoulder, 0.0, b), target);
    EXPECT_EQ(reach_limited_target(shoulder, shoulder, r, b), shoulder);
}

struct Hrp2Run {
    Eigen::MatrixXd q;   // nq x frames
    int limited_frames = 0;
    double worst_wrist_m = 0.0;  // either wrist's distance to its target, frames 120-239 (after the jump onto the offsets)
};

// HRP-2 from half-sitting with the default stack, 240 frames at 120 Hz: the wrists on 2 cm circles
// forward and up from where they hang (reachable: retarget_arm_reach_test.cpp), the offsets added to the
// wrists' targets.
Hrp2Run circles(bool limit, const Eigen::Vector3d& left_out, const Eigen::Vector3d& right_out) {
    FrameSolverOptions options;
    options.limit_wrist_reach = limit;
    test::Hrp2WristCircles scene(options);
    Hrp2Run run;
    run.q.resize(scene.setup.model.nq, 240);
    for (int k = 0; k < 240; ++k) {
        scene.place_wrists(k, left_out, right_out);
        const FrameSolveStats stats = scene.solver.solve(scene.targets, scene.dt, scene.q);
        run.limited_frames += stats.left_reach_limited || stats.right_reach_limited;
        run.q.col(k) = scene.q;
        if (k >= 120) run.worst_wrist_m = std::max(run.worst_wrist_m, scene.worst_wrist_error());
    }
    return run;
}

// Within the reach minus the blend the limit changes nothing: the same motion to the last bit.
// (HRP-2's arms hang nearly straight at half-sitting, within the 2 cm blend of their 0.5 m reach:
// the circles from there are limited on 33 of the 240 frames, so these start 10 cm forward and
// 15 cm up, the elbows bent.)
TEST(ReachLimit, ReachableTargetsGiveTheSameMotionWithOrWithoutTheLimit) {
    const Eigen::Vector3d in(0.10, 0.0, 0.15);
    const Hrp2Run off = circles(false, in, in), on = circles(true, in, in);
    EXPECT_EQ(on.limited_frames, 0);
    EXPECT_EQ(off.q, on.q);
    EXPECT_LT(on.worst_wrist_m, 1e-3);
}

// The left wrist's target 0.5 m in front of where the hand hangs: beyond the 0.5 m arm from the
// shoulder (0.66 m away). The limit is on at every frame, and the metrics still score the wrist
// against the unlimited target: it stays 6.1 cm short at worst over the last second (measured).
// Not the 16 cm of the arm alone: the trunk still leans 10 cm towards the target, the chase that
// src/retarget/reach_limit.hpp explains (HRP-2's stretched arm forward, a range in the way).
TEST(ReachLimit, AnOutOfReachTargetIsLimitedOnEveryFrame) {
    const RobotSetup setup = load_robot_setup("hrp2", "", "");
    const Hrp2Run on = circles(true, Eigen::Vector3d(0.5, 0.0, 0.0), Eigen::Vector3d(0.10, 0.0, 0.15));
    EXPECT_EQ(on.limited_frames, 240);
    EXPECT_GT(on.worst_wrist_m, 0.03);
    EXPECT_LT(on.worst_wrist_m, 0.2);
    EXPECT_TRUE(on.q.allFinite());
    EXPECT_DOUBLE_EQ(setup.left_arm.reach_m, setup.left_arm.length_m);  // HRP-2: no clavicle
}

}  // namespace
}  // namespace mimic::retarget
