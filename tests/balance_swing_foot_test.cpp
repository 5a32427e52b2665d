// Planned feet (src/balance/swing_foot.hpp): minimum jerk, swings that start and end at rest on
// their footprints, stance feet that never move.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "balance_synthetic_walk.hpp"
#include "src/balance/swing_foot.hpp"

using namespace mimic;
using namespace mimic::balance;

namespace {

Footprint at(Foot foot, std::size_t begin, std::size_t end, double x, double y, double yaw) {
    Footprint f;
    f.foot = foot, f.begin_frame = begin, f.end_frame = end;
    f.human = f.robot = Eigen::Vector3d(x, y, yaw);
    return f;
}

}  // namespace

// s(τ) = 10τ³ − 15τ⁴ + 6τ⁵: ends at rest, half way at mid-time, peak rate 1.875 there.
TEST(SwingFoot, MinimumJerkProfile) {
    EXPECT_EQ(minimum_jerk(0.0), 0.0);
    EXPECT_EQ(minimum_jerk(1.0), 1.0);
    EXPECT_NEAR(minimum_jerk(0.5), 0.5, 1e-15);
    EXPECT_NEAR(minimum_jerk_rate(0.5), 1.875, 1e-15);
    EXPECT_EQ(minimum_jerk_rate(0.0), 0.0);
    EXPECT_EQ(minimum_jerk_rate(1.0), 0.0);
    double peak = 0.0;
    for (int i = 0; i <= 10000; ++i) {
        const double t = i / 10000.0, h = 1e-6;
        const double numeric = (minimum_jerk(std::min(1.0, t + h)) - minimum_jerk(std::max(0.0, t - h))) /
                               (std::min(1.0, t + h) - std::max(0.0, t - h));
        EXPECT_NEAR(numeric, minimum_jerk_rate(t), 1e-6) << t;
        peak = std::max(peak, minimum_jerk_rate(t));
    }
    EXPECT_NEAR(peak, 1.875, 1e-12);
}

// A 0.3 m swing over 0.5 s at 1 kHz, the human path a straight line 2 cm to the side of the
// footprints moving at constant speed: the planned path is the footprints' line, its peak speed
// 1.875 Δ/T = 1.125 m/s at mid-swing, its speed at lift and landing ~0, its height peaking at
// the human's rise clamped to the robot's 0.10 m.
TEST(SwingFoot, SwingFollowsTheNormalisedHumanPathAndStartsAndEndsAtRest) {
    const double rate = 1000.0;
    const Footprint lift = at(Foot::left, 0, 101, 0.0, 0.1, 0.0), land = at(Foot::left, 600, 700, 0.3, 0.1, 0.4);
    const std::size_t n = land.begin_frame - (lift.end_frame - 1);  // 500 frames of swing
    std::vector<Eigen::Vector2d> human(n + 1);
    std::vector<double> height(n + 1);
    for (std::size_t j = 0; j <= n; ++j) {
        const double tau = double(j) / double(n);
        human[j] = Eigen::Vector2d(0.3 * tau, 0.12);
        height[j] = 0.15 * std::sin(3.14159265358979 * tau);
    }
    SwingOptions options;
    options.max_height_m = 0.10;
    std::vector<FootPose> out(n - 1);
    plan_swing(lift, land, human.data(), height.data(), options, out.data());
    double peak_speed = 0.0, peak_z = 0.0;
    for (std::size_t j = 0; j + 1 < out.size(); ++j) {
        EXPECT_NEAR(out[j].y, 0.1, 1e-12);  // the 2 cm offset removed at both ends
        const double v = std::hypot(out[j + 1].x - out[j].x, out[j + 1].y - out[j].y) * rate;
        peak_speed = std::max(peak_speed, v);
        peak_z = std::max(peak_z, out[j].z);
    }
    EXPECT_NEAR(peak_speed, 1.875 * 0.3 / 0.5, 1e-4);
    EXPECT_NEAR(peak_z, 0.10, 1e-5);
    EXPECT_NEAR(out[n / 2 - 1].z, 0.10, 1e-12);  // the apex at mid-swing
    // First and last interior frames: speed from the footprint below 1 mm/s, height below 0.1 mm.
    EXPECT_LT(std::hypot(out[0].x - 0.0, out[0].y - 0.1) * rate, 1e-3);
    EXPECT_LT(std::hypot(out.back().x - 0.3, out.back().y - 0.1) * rate, 1e-3);
    EXPECT_LT(out.front().z, 1e-4);
    EXPECT_LT(out.back().z, 1e-4);
    EXPECT_NEAR(out[n / 2 - 1].yaw, 0.2, 1e-12);
    EXPECT_LT(std::abs(out.back().yaw - 0.4) * rate, 1e-3);
}

// A whole take: on every stance frame the pose is the footprint's, to 1e-12 (exactly, in fact),
// the sole at z = 0; swing feet land at under 1 cm/s (issue 17's target) at 120 Hz.
TEST(SwingFoot, StanceFeetNeverMoveAndSwingFeetLandSlowly) {
    std::size_t n = 0;
    const auto swings = test::straight_walk(120.0, 6, 0.5, n);
    const test::SyntheticFeet feet = test::synthetic_feet(n, 120.0, swings, 0.001);
    const StancePhases ph = detect_stance_phases(feet.left, feet.right, 120.0);
    const auto lp = held_positions(feet.left, n), rp = held_positions(feet.right, n);
    std::vector<Footprint> fp = human_footprints(ph, lp, feet.left.forward, rp, feet.right.forward);
    const std::vector<FootPose> left = foot_trajectory(fp, Foot::left, lp, ph.left_floor_z, SwingOptions{});
    ASSERT_EQ(left.size(), n);
    double landing_speed = 0.0, slide = 0.0;
    for (const Footprint& f : fp) {
        if (f.foot != Foot::left) continue;
        for (std::size_t i = f.begin_frame; i < f.end_frame; ++i) {
            slide = std::max({slide, std::abs(left[i].x - f.robot.x()), std::abs(left[i].y - f.robot.y()),
                              std::abs(left[i].yaw - f.robot.z()), std::abs(left[i].z)});
        }
        if (f.begin_frame > 0) {
            const FootPose& a = left[f.begin_frame - 1];
            const FootPose& b = left[f.begin_frame];
            landing_speed = std::max(landing_speed, std::sqrt(std::pow(b.x - a.x, 2) + std::pow(b.y - a.y, 2) +
                                                              std::pow(b.z - a.z, 2)) * 120.0);
        }
    }
    EXPECT_LE(slide, 1e-12);
    std::printf("landing speed max %.4f m/s\n", landing_speed);
    EXPECT_LT(landing_speed, 0.01);
    for (const FootPose& p : left) ASSERT_TRUE(std::isfinite(p.x + p.y + p.z + p.yaw));
}

// A foot without footprints stays at its fallback pose.
TEST(SwingFoot, AFootWithoutFootprintsStaysAtItsFallback) {
    const std::vector<Eigen::Vector3d> human(50, Eigen::Vector3d(1, 2, 3));
    const FootPose fallback{0.5, -0.1, 0.0, 0.2};
    const auto out = foot_trajectory({}, Foot::right, human, 0.0, SwingOptions{}, fallback);
    ASSERT_EQ(out.size(), 50u);
    EXPECT_EQ(out[49].x, 0.5);
    EXPECT_EQ(out[49].yaw, 0.2);
}
