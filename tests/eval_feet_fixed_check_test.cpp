// The feet-fixed suitability check (src/eval/feet_fixed_check.hpp) on HN tracks whose speeds and
// travel are known exactly. The real takes' verdicts are in retarget_take_test.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "src/eval/feet_fixed_check.hpp"

namespace {

using namespace mimic;

constexpr double kRate = 120.0;

// 121 frames: both feet still, the left hand still, the right hand along x at `hand_mps` (robot
// scale); the left foot slides `foot_travel` m along y over the take.
std::vector<hn::HnFrame> take(double hand_mps, double foot_travel) {
    std::vector<hn::HnFrame> hn(121);
    for (std::size_t i = 0; i < hn.size(); ++i) {
        const double t = double(i) / kRate;
        hn::HnFrame& f = hn[i];
        f[hn::HnElement::left_hand] = {0.3, 0.2, 1.0};
        f[hn::HnElement::right_hand] = {0.3 + hand_mps * t, -0.2, 1.0};
        f[hn::HnElement::left_foot] = {0.0, 0.1 + foot_travel * double(i) / double(hn.size() - 1), 0.0};
        f[hn::HnElement::right_foot] = {0.0, -0.1, 0.0};
        for (hn::HnElement e : {hn::HnElement::left_hand, hn::HnElement::right_hand, hn::HnElement::left_foot, hn::HnElement::right_foot})
            f.set_valid(e, true);
    }
    return hn;
}

TEST(FeetFixedCheck, SlowStillTakeSuits) {
    const eval::FeetFixedCheck c = eval::check_feet_fixed(take(0.2, 0.0), 1.0, kRate, 0);
    EXPECT_TRUE(c.suitable());
    EXPECT_NEAR(c.hand_speed_median_mps, 0.2, 1e-12);
    EXPECT_NEAR(c.hand_speed_peak_mps, 0.2, 1e-12);
    EXPECT_EQ(c.fast_hand_fraction, 0.0);
    EXPECT_EQ(c.left_foot_travel_m, 0.0);
}

// Scale 0.5 (a robot half the performer's height): 0.6 m/s on the robot is 1.2 m/s for the
// performer, over the thesis's 1 m/s on every frame; the left foot's 0.2 m slide is a step.
TEST(FeetFixedCheck, FastHandsAndTravellingFeetAreNamed) {
    const eval::FeetFixedCheck c = eval::check_feet_fixed(take(0.6, 0.2), 0.5, kRate, 30);
    EXPECT_NEAR(c.hand_speed_median_mps, 1.2, 1e-12);
    EXPECT_NEAR(c.fast_hand_fraction, 1.0, 1e-12);
    EXPECT_NEAR(c.left_foot_travel_m, 0.2, 1e-12);
    EXPECT_EQ(c.right_foot_travel_m, 0.0);
    EXPECT_NEAR(c.velocity_limit_fraction, 30.0 / 121.0, 1e-12);
    ASSERT_EQ(c.reasons.size(), 3u);
    EXPECT_NE(c.reasons[0].find("feet travel up to 0.20 m"), std::string::npos) << c.reasons[0];
    EXPECT_NE(c.reasons[1].find("faster than 1.0 m/s on 100% of the frames (median 1.20"), std::string::npos) << c.reasons[1];
    EXPECT_NE(c.reasons[2].find("velocity limit on 25% of the frames"), std::string::npos) << c.reasons[2];
}

// A lost hand sample (an invalid or NaN element) leaves out the speeds that would need it, and a
// take with no hands at all reports no speed instead of a NaN.
TEST(FeetFixedCheck, MissingSamplesAreSkippedNotNaN) {
    std::vector<hn::HnFrame> hn = take(0.6, 0.0);
    hn[60][hn::HnElement::right_hand] = Eigen::Vector3d::Constant(std::nan(""));
    hn[61].set_valid(hn::HnElement::right_hand, false);
    const eval::FeetFixedCheck c = eval::check_feet_fixed(hn, 0.5, kRate, 0);
    EXPECT_NEAR(c.hand_speed_peak_mps, 1.2, 1e-12);
    // Frames 59-62 need sample 60 or 61: there only the still left hand has a speed (0). The
    // others of frames 1-119 are fast.
    EXPECT_NEAR(c.fast_hand_fraction, 115.0 / 119.0, 1e-12);
    std::vector<hn::HnFrame> empty(10);
    const eval::FeetFixedCheck none = eval::check_feet_fixed(empty, 1.0, kRate, 0);
    EXPECT_EQ(none.hand_speed_peak_mps, 0.0);
    EXPECT_EQ(none.left_foot_travel_m, 0.0);
    EXPECT_TRUE(none.suitable());
}

}  // namespace
