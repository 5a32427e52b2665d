// The ZMP reference (src/balance/zmp_reference.hpp) on a synthetic walk: on the support sole in
// single support, continuous through double support, in the middle of the feet at the start and
// the end.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "balance_synthetic_walk.hpp"
#include "src/balance/zmp_reference.hpp"

using namespace mimic;
using namespace mimic::balance;

namespace {

struct Walk {
    std::size_t n = 0;
    StancePhases phases;
    std::vector<Footprint> prints;
};

Walk walk(double dss_extra_s = 0.0) {
    Walk w;
    auto swings = test::straight_walk(120.0, 6, 0.5, w.n);
    if (dss_extra_s > 0) {  // a long pause after the third step
        const std::size_t extra = std::size_t(std::lround(dss_extra_s * 120.0));
        for (std::size_t k = 3; k < swings.size(); ++k) swings[k].lift += extra, swings[k].land += extra;
        w.n += extra;
    }
    const test::SyntheticFeet feet = test::synthetic_feet(w.n, 120.0, swings, 0.0005);
    w.phases = detect_stance_phases(feet.left, feet.right, 120.0);
    const auto lp = held_positions(feet.left, w.n), rp = held_positions(feet.right, w.n);
    w.prints = human_footprints(w.phases, lp, feet.left.forward, rp, feet.right.forward);
    return w;
}

}  // namespace

TEST(ZmpReference, OnTheSupportSoleInSingleSupportAndContinuousInDoubleSupport) {
    const Walk w = walk();
    const std::vector<Eigen::Vector2d> z = zmp_reference(w.phases, w.prints, kHrp2Sole);
    ASSERT_EQ(z.size(), w.n);
    std::vector<int> lp, rp;
    footprint_per_frame(w.prints, w.n, lp, rp);
    double max_jump = 0.0;
    for (std::size_t i = 0; i < w.n; ++i) {
        const SupportPhase p = w.phases.phase[i];
        if (p == SupportPhase::left_support) {
            EXPECT_EQ(z[i], sole_center(w.prints[std::size_t(lp[i])], kHrp2Sole)) << i;
        } else if (p == SupportPhase::right_support) {
            EXPECT_EQ(z[i], sole_center(w.prints[std::size_t(rp[i])], kHrp2Sole)) << i;
        }
        if (i > 0) max_jump = std::max(max_jump, (z[i] - z[i - 1]).norm());
    }
    // No step: the largest move in one frame, a 0.19-0.3 m transfer by minimum jerk over a
    // 0.15 s double support (18 frames): 1.875 x 0.31 m / 16 = 36 mm (measured 36.4).
    std::printf("largest ZMP reference move in a frame: %.4f m\n", max_jump);
    EXPECT_LT(max_jump, 0.04);
    // The first frame: the middle of the feet (the robot starts at rest), at the sole centres.
    EXPECT_NEAR(z[0].x(), 0.015, 1e-3);
    EXPECT_NEAR(z[0].y(), 0.0, 1e-3);
    // The last: the middle of the final feet (both at x = 1.25).
    EXPECT_NEAR(z.back().x(), 1.25 + 0.015, 2e-3);
    EXPECT_NEAR(z.back().y(), 0.0, 1e-3);
}

// A 2 s pause in double support: the ZMP goes to the middle of the feet within 0.2 s, holds it,
// and reaches the next support sole when the next foot lifts.
TEST(ZmpReference, ALongDoubleSupportGoesToTheMiddleAndBackBeforeTheLift) {
    const Walk w = walk(2.0);
    const std::vector<Eigen::Vector2d> z = zmp_reference(w.phases, w.prints, kHrp2Sole);
    // The long double support: the one after the third landing.
    std::size_t a = 0, b = 0;
    for (std::size_t i = 1; i < w.n; ++i) {
        if (w.phases.phase[i] == SupportPhase::double_support && w.phases.phase[i - 1] != SupportPhase::double_support) {
            a = i, b = i;
            while (b < w.n && w.phases.phase[b] == SupportPhase::double_support) ++b;
            if (double(b - a) / 120.0 > 1.0) break;
        }
    }
    ASSERT_GT(double(b - a) / 120.0, 2.0);
    std::vector<int> lp, rp;
    footprint_per_frame(w.prints, w.n, lp, rp);
    const Eigen::Vector2d middle =
        0.5 * (sole_center(w.prints[std::size_t(lp[a])], kHrp2Sole) + sole_center(w.prints[std::size_t(rp[a])], kHrp2Sole));
    for (std::size_t i = a + 24; i + 24 < b; ++i) EXPECT_NEAR((z[i] - middle).norm(), 0.0, 1e-12) << i;
    // At b the next foot (the left, which did not lift) carries the robot: the ZMP is on it.
    ASSERT_NE(w.phases.phase[b], SupportPhase::double_support);
    const int next = w.phases.phase[b] == SupportPhase::left_support ? lp[b] : rp[b];
    EXPECT_NEAR((z[b - 1] - sole_center(w.prints[std::size_t(next)], kHrp2Sole)).norm(), 0.0, 2e-3);
    EXPECT_EQ(z[b], sole_center(w.prints[std::size_t(next)], kHrp2Sole));
}
