// The CoM anticipation model (thesis eq. 4.15) and the stance detector on synthetic feet/head.
#include <gtest/gtest.h>

#include "src/balance/com_anticipation.hpp"
#include "src/balance/stance_detection.hpp"

namespace {

using namespace mimic;
using namespace mimic::balance;

TEST(ComAnticipation, DoubleSupportFollowsAlphaOfTheSidewaysHeadMotion) {
    ComAnticipationOptions o;  // alpha 0.12
    o.max_speed_mps = 0;
    ComAnticipation com(o, {0.01, 0.0}, {0.0, 0.1}, {0.0, -0.1});
    // The head moves 0.1 m to the left over 1 s at 100 Hz, and 0.05 m forward.
    for (int i = 0; i < 100; ++i) com.step(Stance::double_support, {0.05, 0.1}, 0.01);
    EXPECT_NEAR(com.target().y(), 0.12 * 0.1, 1e-12);
    EXPECT_NEAR(com.target().x(), 0.01, 1e-12);  // only the component across the feet counts
}

TEST(ComAnticipation, SingleSupportGoesOverTheSupportFootAtLimitedSpeed) {
    ComAnticipationOptions o;  // beta 0.01 s, 0.3 m/s
    ComAnticipation com(o, {0.0, 0.0}, {0.02, 0.1}, {0.02, -0.1});
    com.step(Stance::right_support, {0.0, -0.2}, 0.01);
    EXPECT_NEAR(com.target().norm(), 0.003, 1e-12);  // 0.3 m/s x 10 ms
    for (int i = 0; i < 100; ++i) com.step(Stance::right_support, {0.0, -0.2}, 0.01);
    EXPECT_NEAR(com.target().x(), 0.02, 1e-12);
    EXPECT_NEAR(com.target().y(), -0.1 - 0.01 * 0.2, 1e-12);
}

TEST(ComAnticipation, NonFiniteHeadVelocityKeepsTheTarget) {
    ComAnticipation com({}, {0.0, 0.0}, {0.0, 0.1}, {0.0, -0.1});
    com.step(Stance::double_support, {0.0, std::nan("")}, 0.01);
    EXPECT_TRUE(com.target().allFinite());
    EXPECT_EQ(com.target(), Eigen::Vector2d(0, 0));
}

hn::HnFrame feet(double left_z, double right_z, double left_x = 0.0) {
    hn::HnFrame f;
    f[hn::HnElement::left_foot] = {left_x, 0.1, 0.08 + left_z};
    f[hn::HnElement::right_foot] = {0.0, -0.1, 0.08 + right_z};
    f.set_valid(hn::HnElement::left_foot, true);
    f.set_valid(hn::HnElement::right_foot, true);
    return f;
}

TEST(StanceDetection, LiftAndLandWithHysteresis) {
    StanceDetector d;  // lift 4 cm, land 2.5 cm
    EXPECT_EQ(d.step(feet(0, 0), 0.01), Stance::double_support);
    EXPECT_EQ(d.step(feet(0.03, 0), 0.01), Stance::double_support);  // 3 cm: not lifted yet
    EXPECT_EQ(d.step(feet(0.05, 0), 0.01), Stance::right_support);
    EXPECT_EQ(d.step(feet(0.03, 0), 0.01), Stance::right_support);   // above the land threshold
    EXPECT_EQ(d.step(feet(0.02, 0), 0.01), Stance::double_support);
    EXPECT_EQ(d.step(feet(0.0, 0.06), 0.01), Stance::left_support);
}

TEST(StanceDetection, ASlidingFootCountsAsLifted) {
    StanceDetector d;  // lift speed 0.4 m/s
    d.step(feet(0, 0, 0.0), 0.01);
    EXPECT_EQ(d.step(feet(0, 0, 0.006), 0.01), Stance::right_support);  // 0.6 m/s forward
}

}  // namespace
