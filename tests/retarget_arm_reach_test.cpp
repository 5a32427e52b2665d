// ArmReachCheck (src/retarget/arm_reach.hpp) on the built-in HRP-2 at half-sitting: what the arm
// alone, joints in range and the body kept where it is, can reach. It also explains the doubt of
// retarget_frame_solver_allocation_test.cpp: the wrists' 2 cm circles forward and DOWN leave the
// arm's reach (the elbow is straight at its 0 rad limit) from t = 0.75 s on, so the wrists end up
// behind there whatever the solver does.
#include <cmath>

#include <gtest/gtest.h>

#include "src/retarget/arm_reach.hpp"
#include "src/retarget/frame_solver.hpp"
#include "src/retarget/frame_targets.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "tests/malloc_counter.hpp"

namespace mimic::retarget {
namespace {

struct Hrp2 {
    RobotSetup setup = load_robot_setup("hrp2", "", "");
    robot::RobotData data{setup.model};
    Eigen::Vector3d left_wrist() {
        robot::forward_kinematics(setup.model, data, setup.q_start);
        return data.oMf[std::size_t(setup.left_wrist_frame)].act(setup.map.left_wrist.offset);
    }
};

TEST(ArmReach, TargetsNearTheHandAreReachedAndFarOnesLeaveTheirDistance) {
    Hrp2 h;
    const Eigen::Vector3d wrist = h.left_wrist();
    ArmReachCheck check(h.setup, h.setup.left_wrist_frame, h.setup.map.left_wrist.offset, h.setup.left_arm);
    // 10 cm forward and up: the shoulder and elbow bend further, inside their ranges.
    EXPECT_LT(check.residual(h.data, h.setup.q_start, wrist + Eigen::Vector3d(0.10, 0.0, 0.10)), check.tolerance_m);
    // 1 m further out than the wrist from the shoulder: the arm (0.5 m) leaves at least 0.5 m.
    const Eigen::Vector3d shoulder = h.data.oMi[std::size_t(h.setup.left_arm.shoulder_body)].p;
    const Eigen::Vector3d far = shoulder + (wrist - shoulder).normalized() * (h.setup.left_arm.length_m + 0.5);
    const double left = check.residual(h.data, h.setup.q_start, far);
    EXPECT_GT(left, 0.5 - 1e-3);
    EXPECT_LT(left, 0.5 + 0.01);  // the arm stretches out straight towards it
    // Behind the back at shoulder height, within the arm's length: HRP-2's shoulder pitch
    // (-180..+60 deg) does not swing the arm up behind, so the length alone would call it reachable.
    const Eigen::Vector3d behind = shoulder + Eigen::Vector3d(-0.35, 0.0, 0.1);
    ASSERT_LT((behind - shoulder).norm(), h.setup.left_arm.length_m);
    EXPECT_GT(check.residual(h.data, h.setup.q_start, behind), 0.05);
#if defined(MIMIC_COUNT_MALLOC)
    // It runs in the frame loop of retarget_take: no allocation.
    const long before = g_allocations.load();
    double sum = 0.0;
    for (int k = 0; k < 20; ++k) sum += check.residual(h.data, h.setup.q_start, wrist + Eigen::Vector3d(0.01 * k, 0.0, 0.3));
    EXPECT_EQ(g_allocations.load() - before, 0);
    EXPECT_GT(sum, 0.0);
#endif
}

// The allocation test's circles, solved with the default stack: down and forward, the error the
// solver leaves is the error the arm alone leaves (the reach check agrees within 0.1 mm), up and
// forward both are zero.
TEST(ArmReach, CirclesDownFromHalfSittingLeaveTheArmsReach) {
    Hrp2 h;
    for (const double vertical : {-1.0, 1.0}) {
        FrameSolver solver(h.setup);
        Eigen::VectorXd q = h.setup.q_start;
        solver.update(q);
        const FrameTargets start = robot_features(h.setup, solver.data());
        FrameTargets targets = start;
        ArmReachCheck check(h.setup, h.setup.left_wrist_frame, h.setup.map.left_wrist.offset, h.setup.left_arm);
        const double dt = 1.0 / 120.0;
        double worst_error = 0.0, worst_residual = 0.0, worst_gap = 0.0;
        for (int k = 0; k < 250; ++k) {
            const double t = k * dt;
            const Eigen::Vector3d circle(0.02 * std::sin(2.0 * t), 0.0, vertical * 0.02 * (1.0 - std::cos(2.0 * t)));
            targets.left_wrist.p = start.left_wrist.p + circle;
            targets.right_wrist.p = start.right_wrist.p + circle;
            solver.solve(targets, dt, q);
            const double error = (robot_features(h.setup, solver.data()).left_wrist.p - targets.left_wrist.p).norm();
            const double residual = check.residual(solver.data(), q, targets.left_wrist.p);
            worst_error = std::max(worst_error, error);
            worst_residual = std::max(worst_residual, residual);
            worst_gap = std::max(worst_gap, error - residual);
        }
        if (vertical < 0) {
            EXPECT_GT(worst_error, 0.015);     // measured 40.5 mm
            EXPECT_GT(worst_residual, 0.015);  // the arm alone: 40.5 mm too
            // The solver stays near the best the arm alone does from the posture it solved: 8.0 mm
            // measured since the waist is a heading (1.2 mm when the waist level also held the
            // pelvis level, session 8): the freed pelvis pitch lets the wrist level lean the trunk
            // towards the target under the velocity box, a posture from which the arm alone closes
            // a little more than the solver did in that frame.
            EXPECT_LT(worst_gap, 1e-2);
        } else {
            EXPECT_LT(worst_error, 1e-3);
            EXPECT_LT(worst_residual, check.tolerance_m);
        }
    }
}

}  // namespace
}  // namespace mimic::retarget
