// The smoothness measures of src/eval/motion_smoothness.hpp on motions whose reversals are known
// by construction: a smooth swing has none, a period-2 alternation on 40 frames has 40.
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

#include "src/eval/motion_smoothness.hpp"

namespace {

using mimic::eval::count_reversals;
using mimic::eval::describe_smoothness;
using mimic::eval::measure_smoothness;

constexpr double kRate = 120.0;
constexpr double kDt = 1.0 / kRate;
constexpr int kFrames = 600;  // 5 s

// 0.5 rad at 1 Hz: the turning points pass through zero velocity, so nothing reverses at speed.
Eigen::RowVectorXd swing() {
    Eigen::RowVectorXd x(kFrames);
    for (int i = 0; i < kFrames; ++i) x[i] = 0.5 * std::sin(2.0 * std::numbers::pi * i * kDt);
    return x;
}

// +-amplitude on frames [100, 140), alternating: every one of those 40 frames turns back at speed.
Eigen::RowVectorXd alternation(double amplitude) {
    Eigen::RowVectorXd x = Eigen::RowVectorXd::Zero(kFrames);
    for (int i = 100; i < 140; ++i) x[i] = (i % 2 == 0 ? amplitude : -amplitude);
    return x;
}

TEST(MotionSmoothness, ASmoothSwingNeverReversesAtSpeed) {
    EXPECT_EQ(count_reversals(swing(), kDt, 0.25), 0);
    // Its 10 turning points (t = 0.25 + 0.5 k s) do reverse without a speed floor: the floor is
    // what leaves them out.
    EXPECT_EQ(count_reversals(swing(), kDt, 0.0), 10);
}

TEST(MotionSmoothness, APeriodTwoAlternationReversesOnEachOfItsFrames) {
    EXPECT_EQ(count_reversals(alternation(0.05), kDt, 0.25), 40);
    // Below the floor (0.001 rad a frame is 0.12 rad/s of the smaller step) it does not count.
    EXPECT_EQ(count_reversals(alternation(0.0005), kDt, 0.25), 0);
}

TEST(MotionSmoothness, JointsChatterAndAccelerationsAgainstTheirTargets) {
    Eigen::MatrixXd joints(2, kFrames);
    joints.row(0) = swing();
    joints.row(1) = swing() + alternation(0.05);
    const Eigen::VectorXd v_max = Eigen::VectorXd::Constant(2, 5.0);  // floor 0.25 rad/s
    // One tracked point: the target swings 0.2 m, the robot adds the alternation.
    Eigen::MatrixXd target(1, kFrames), achieved(1, kFrames);
    target.row(0) = 0.4 * swing();
    achieved.row(0) = target.row(0) + alternation(0.01);
    const auto s = measure_smoothness(joints, v_max, kDt, target, achieved);
    EXPECT_DOUBLE_EQ(s.duration_s, 5.0);
    ASSERT_EQ(s.joints.size(), 2u);
    EXPECT_EQ(s.joints[0].joint, 1);  // the most reversing first
    EXPECT_EQ(s.joints[0].reversals, 40);
    EXPECT_EQ(s.joints[1].reversals, 0);
    EXPECT_DOUBLE_EQ(s.joint_reversals_per_s, 40.0 / 2.0 / 5.0);
    // The smooth joint's accelerations: 0.5 (2 pi)^2 = 19.74 rad/s^2 at most, and the 95th
    // percentile of |sin| over a uniform phase is sin(0.95 pi / 2) = 0.9969 of it.
    EXPECT_NEAR(s.joints[1].acceleration_max, 0.5 * 4.0 * std::numbers::pi * std::numbers::pi, 0.01);
    EXPECT_NEAR(s.joints[1].acceleration_p95, 19.68, 0.1);  // 19.63 from the 598 sampled values
    // The chattering joint: a second difference of 4 x 0.05 rad, 2,880 rad/s^2.
    EXPECT_NEAR(s.joints[0].acceleration_max, 0.2 * kRate * kRate, 300.0);
    // The whole joint motion turns back on the 40 frames (cos < -0.3 at over 0.5 rad/s).
    EXPECT_EQ(s.chatter_frames, 40);
    EXPECT_DOUBLE_EQ(s.target_reversals_per_s, 0.0);
    EXPECT_DOUBLE_EQ(s.achieved_reversals_per_s, 40.0 / 5.0);
    const std::string line = describe_smoothness(s);
    EXPECT_NE(line.find("chatter on 40 frames"), std::string::npos) << line;
    EXPECT_NE(line.find("their targets 0.0"), std::string::npos) << line;
}

TEST(MotionSmoothness, AStillRobotHasNothingToReport) {
    const Eigen::MatrixXd joints = Eigen::MatrixXd::Zero(3, kFrames);
    const auto s = measure_smoothness(joints, Eigen::VectorXd::Constant(3, 3.0), kDt, Eigen::MatrixXd(0, kFrames),
                                      Eigen::MatrixXd(0, kFrames));
    EXPECT_EQ(s.chatter_frames, 0);
    EXPECT_DOUBLE_EQ(s.joint_reversals_per_s, 0.0);
    EXPECT_DOUBLE_EQ(s.acceleration_p95, 0.0);
    // Two frames or fewer: no step pair at all.
    const auto tiny = measure_smoothness(Eigen::MatrixXd::Ones(1, 2), Eigen::VectorXd::Constant(1, 1.0), kDt,
                                         Eigen::MatrixXd(0, 2), Eigen::MatrixXd(0, 2));
    EXPECT_EQ(tiny.chatter_frames, 0);
    EXPECT_EQ(tiny.joints[0].reversals, 0);
}

TEST(MotionSmoothness, RefusesMismatchedInputs) {
    const Eigen::MatrixXd joints = Eigen::MatrixXd::Zero(2, 10);
    EXPECT_THROW(measure_smoothness(joints, Eigen::VectorXd::Ones(3), kDt, Eigen::MatrixXd(0, 10), Eigen::MatrixXd(0, 10)),
                 std::invalid_argument);
    EXPECT_THROW(measure_smoothness(joints, Eigen::VectorXd::Ones(2), 0.0, Eigen::MatrixXd(0, 10), Eigen::MatrixXd(0, 10)),
                 std::invalid_argument);
    EXPECT_THROW(measure_smoothness(joints, Eigen::VectorXd::Ones(2), kDt, Eigen::MatrixXd(1, 10), Eigen::MatrixXd(2, 10)),
                 std::invalid_argument);
}

}  // namespace
