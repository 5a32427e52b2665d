// The local-track regression bridge (src/capture/local_track_regression.*): a marker sliding on
// its segment with a joint angle that a neighbour's local track encodes.
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "src/capture/local_track_regression.hpp"

using namespace mimic::capture;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// 600 frames at 120 Hz of a gait-like knee angle theta(t) (1 Hz, plus a slower 0.37 Hz term so no
// two cycles are alike). The neighbour (a shank marker in the thigh's frame) swings on a 0.4 m
// circle with theta; the target (a thigh skin marker) slides by 8 mm per radian along the thigh
// and 3 mm per radian sideways: linear in the neighbour's coordinates only to first order.
LocalTracks sliding_marker(std::size_t frames = 600) {
    LocalTracks t;
    t.target.resize(3, Eigen::Index(frames));
    t.neighbours.assign(2, Eigen::Matrix3Xd(3, Eigen::Index(frames)));
    for (std::size_t f = 0; f < frames; ++f) {
        const double s = double(f) / 120.0;
        const double theta = 0.6 + 0.5 * std::sin(2.0 * std::numbers::pi * s) + 0.2 * std::sin(2.0 * std::numbers::pi * 0.37 * s);
        const auto c = Eigen::Index(f);
        t.neighbours[0].col(c) = Eigen::Vector3d(0.4 * std::sin(theta), 0.02, -0.4 * std::cos(theta));
        t.neighbours[1].col(c) = Eigen::Vector3d(0.1, -0.05 + 0.001 * std::sin(7.0 * s), 0.3);  // still: no information
        t.target.col(c) = Eigen::Vector3d(0.05, 0.07 + 0.003 * theta, -0.2 + 0.008 * theta);
    }
    return t;
}

double rms_error(const Eigen::Matrix3Xd& fill, const Eigen::Matrix3Xd& truth) {
    return std::sqrt((fill - truth).colwise().squaredNorm().mean());
}

}  // namespace

TEST(LocalTrackRegression, FollowsASlideTheNeighbourEncodes) {
    const LocalTracks truth = sliding_marker();
    LocalTracks cut = truth;
    const std::size_t first = 300, end = 420;  // 1 s: a whole knee cycle
    cut.target.middleCols(first, end - first).setConstant(kNaN);
    const LocalTrackBridge bridge = bridge_local_track_by_regression(cut, first, end);
    const Eigen::Matrix3Xd expected = truth.target.middleCols(first, end - first);
    ASSERT_EQ(bridge.fill.cols(), Eigen::Index(end - first));
    ASSERT_TRUE(bridge.fill.allFinite());
    // The straight bridge (no neighbour) misses the slide by millimetres over the cycle...
    LocalTrackRegressionOptions straight;
    straight.neighbour_counts = {0};
    straight.edge_slope_decay_frames = {0.0};  // the straight line: no edge slopes either,
    straight.edge_offset_decay_frames = {};    // nor relaxing edge offsets
    const double straight_rms = rms_error(bridge_local_track_by_regression(cut, first, end, straight).fill, expected);
    EXPECT_GT(straight_rms, 1.5e-3);
    // ...(3.18 mm) the regression on the shank marker follows it within 0.2 mm (0.14 mm: the map
    // is linear in sin/cos of theta only to first order, the residual is the curvature).
    std::printf("straight %.3f mm, regression %.3f mm (%zu neighbours, ridge %g, %zu edge frames), validation %.3f mm\n",
                straight_rms * 1e3, rms_error(bridge.fill, expected) * 1e3, bridge.neighbours, bridge.ridge,
                bridge.edge_frames, bridge.validation_rms_m * 1e3);
    EXPECT_GE(bridge.neighbours, 1u);
    EXPECT_LT(rms_error(bridge.fill, expected), 0.2e-3);
    EXPECT_LT(rms_error(bridge.fill, expected), 0.05 * straight_rms);
    EXPECT_EQ(bridge.validation_gaps, 16u);
    EXPECT_LT(bridge.validation_rms_m, 0.2e-3);  // 0.086 mm on the pseudo-gaps
}

TEST(LocalTrackRegression, StraightBridgeMeetsBothEdges) {
    // No neighbour: the mean plus the edge residuals blended linearly is the straight line
    // between the two edge samples.
    LocalTracks t;
    t.target.resize(3, 50);
    for (Eigen::Index f = 0; f < 50; ++f) t.target.col(f) = Eigen::Vector3d(0.001 * double(f * f), 0.2, -0.01 * double(f));
    const Eigen::Vector3d a = t.target.col(19), b = t.target.col(30);
    t.target.middleCols(20, 10).setConstant(kNaN);
    LocalTrackRegressionOptions o;
    o.edge_frames = {1};
    o.edge_slope_decay_frames = {0.0};
    o.edge_offset_decay_frames = {};
    const LocalTrackBridge bridge = bridge_local_track_by_regression(t, 20, 30, o);
    EXPECT_EQ(bridge.neighbours, 0u);
    for (Eigen::Index i = 0; i < 10; ++i) {
        const double s = double(i + 1) / 11.0;
        EXPECT_LT((bridge.fill.col(i) - ((1.0 - s) * a + s * b)).norm(), 1e-12) << i;
    }
}

TEST(LocalTrackRegression, OneSidedAndEmptyAndMissingNeighbour) {
    LocalTracks truth = sliding_marker(300);
    // A gap running to the end: the residual of the one measured side is held.
    LocalTracks end_gap = truth;
    end_gap.target.rightCols(60).setConstant(kNaN);
    const auto held = bridge_local_track_by_regression(end_gap, 240, 300);
    ASSERT_TRUE(held.fill.allFinite());
    EXPECT_LT(rms_error(held.fill, truth.target.rightCols(60)), 0.5e-3);
    // The neighbour lost in part of the gap: those frames stay NaN, the others are bridged.
    LocalTracks lost = truth;
    lost.target.middleCols(100, 40).setConstant(kNaN);
    lost.neighbours[0].middleCols(110, 5).setConstant(kNaN);
    const auto partial = bridge_local_track_by_regression(lost, 100, 140);
    EXPECT_GE(partial.neighbours, 1u);
    EXPECT_TRUE(std::isnan(partial.fill(0, 12)));
    EXPECT_TRUE(partial.fill.col(0).allFinite());
    EXPECT_TRUE(partial.fill.col(39).allFinite());
    // Nothing measured at all: nothing to bridge from, all NaN, no crash.
    LocalTracks empty = truth;
    empty.target.setConstant(kNaN);
    const auto none = bridge_local_track_by_regression(empty, 100, 140);
    EXPECT_EQ(none.fill.cols(), 40);
    EXPECT_TRUE(none.fill.array().isNaN().all());
    // Out-of-range gap bounds are clamped to the window.
    const auto clamped = bridge_local_track_by_regression(lost, 100, 10000);
    EXPECT_EQ(clamped.fill.cols(), 200);
}

TEST(LocalTrackRegression, EdgeSlopesFollowACurvingTrackAcrossAShortGap) {
    // No neighbour knows anything: the target's local track curves (a 1.5 Hz, 6 mm slide), so
    // across a 0.1 s gap the straight blend between the edges misses the bulge; the residual's
    // slope at each edge, carried in and decaying, follows it. The cross-validation picks it.
    LocalTracks t;
    const Eigen::Index frames = 600;
    t.target.resize(3, frames);
    t.neighbours.assign(1, Eigen::Matrix3Xd(3, frames));
    for (Eigen::Index f = 0; f < frames; ++f) {
        const double s = double(f) / 120.0;
        t.target.col(f) = Eigen::Vector3d(0.05 + 0.006 * std::sin(2.0 * std::numbers::pi * 1.5 * s), 0.07, -0.2);
        t.neighbours[0].col(f) = Eigen::Vector3d(0.1, -0.05 + 0.001 * std::sin(7.0 * s), 0.3);
    }
    const LocalTracks truth = t;
    const std::size_t first = 310, end = 322;  // 12 frames across the slide's steepest part
    t.target.middleCols(first, end - first).setConstant(kNaN);
    const Eigen::Matrix3Xd expected = truth.target.middleCols(first, end - first);
    LocalTrackRegressionOptions no_slope;
    no_slope.edge_slope_decay_frames = {0.0};
    no_slope.edge_offset_decay_frames = {};
    const double blend_rms = rms_error(bridge_local_track_by_regression(t, first, end, no_slope).fill, expected);
    const LocalTrackBridge sloped = bridge_local_track_by_regression(t, first, end);
    const double sloped_rms = rms_error(sloped.fill, expected);
    std::printf("linear blend %.4f mm, edge slopes %.4f mm (tau %g frames, %zu edge frames)\n", blend_rms * 1e3,
                sloped_rms * 1e3, sloped.edge_slope_decay_frames, sloped.edge_frames);
    EXPECT_GT(blend_rms, 0.15e-3);  // 0.204 mm
    EXPECT_LT(sloped_rms, 0.08e-3);  // 0.052 mm (tau 8 frames chosen)
    EXPECT_LT(sloped_rms, 0.5 * blend_rms);
    EXPECT_GT(sloped.edge_slope_decay_frames, 0.0);
}

TEST(LocalTrackRegression, EdgeSlopesAreDroppedWhereTheyDoNotRehearse) {
    // A jittering local track (0.5 mm white noise on a still marker, as the CMU take's mates'
    // fit gives): a slope fitted over five noisy frames is noise, carried into the gap it only adds
    // error, the pseudo-gaps show it and the cross-validation keeps the plain blend (or at most a
    // fast-decaying slope, whose error stays below the blend's plus 10%).
    LocalTracks t;
    const Eigen::Index frames = 1200;
    t.target.resize(3, frames);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, 0.5e-3);
    for (Eigen::Index f = 0; f < frames; ++f)
        t.target.col(f) = Eigen::Vector3d(0.05 + noise(rng), 0.07 + noise(rng), -0.2 + noise(rng));
    const LocalTracks truth = t;
    const std::size_t first = 600, end = 720;
    t.target.middleCols(first, end - first).setConstant(kNaN);
    const Eigen::Matrix3Xd expected = truth.target.middleCols(first, end - first);
    LocalTrackRegressionOptions no_slope;
    no_slope.edge_slope_decay_frames = {0.0};
    no_slope.edge_offset_decay_frames = {};
    const double blend_rms = rms_error(bridge_local_track_by_regression(t, first, end, no_slope).fill, expected);
    const LocalTrackBridge chosen = bridge_local_track_by_regression(t, first, end);
    const double chosen_rms = rms_error(chosen.fill, expected);
    LocalTrackRegressionOptions forced;
    forced.edge_frames = {1};
    forced.edge_slope_decay_frames = {20.0};
    forced.edge_offset_decay_frames = {};
    const double forced_rms = rms_error(bridge_local_track_by_regression(t, first, end, forced).fill, expected);
    std::printf("blend %.3f mm, chosen %.3f mm (tau %g), slope forced (1 edge frame, tau 20) %.3f mm\n",
                blend_rms * 1e3, chosen_rms * 1e3, chosen.edge_slope_decay_frames, forced_rms * 1e3);
    EXPECT_GT(forced_rms, 1.2 * blend_rms);
    EXPECT_LT(chosen_rms, 1.1 * blend_rms);
}

TEST(LocalTrackRegression, EdgeOffsetsRelaxWhereTheResidualForgets) {
    // No neighbour knows anything, and the local track carries short swings (two-sided
    // exponentials of 8 frames, 2 mm, every 40-80 frames, as a skin marker shaken by impacts):
    // an offset seen at a gap edge is gone 20 frames later. The straight blend carries the edge
    // offsets across the whole 1 s gap; the Ornstein-Uhlenbeck bridge relaxes to the mean, and the
    // pseudo-gaps (same swings elsewhere in the window) choose it.
    LocalTracks t;
    const Eigen::Index frames = 2400;
    t.target.setZero(3, frames);
    std::mt19937_64 rng(5);
    std::normal_distribution<double> amplitude(0.0, 2e-3);
    std::vector<std::pair<double, Eigen::Vector3d>> swings;
    for (double c = 30.0; c < double(frames); c += 40.0 + double(rng() % 41))
        swings.push_back({c, Eigen::Vector3d(amplitude(rng), amplitude(rng), amplitude(rng))});
    swings.push_back({1196.0, Eigen::Vector3d(3e-3, -2e-3, 1e-3)});  // one just before the gap
    for (Eigen::Index f = 0; f < frames; ++f) {
        t.target.col(f) = Eigen::Vector3d(0.05, 0.07, -0.2);
        for (const auto& [c, a] : swings) t.target.col(f) += a * std::exp(-std::abs(double(f) - c) / 8.0);
    }
    const LocalTracks truth = t;
    const std::size_t first = 1200, end = 1320;
    t.target.middleCols(first, end - first).setConstant(kNaN);
    const Eigen::Matrix3Xd expected = truth.target.middleCols(first, end - first);
    LocalTrackRegressionOptions straight;
    straight.edge_offset_decay_frames = {};
    const double straight_rms = rms_error(bridge_local_track_by_regression(t, first, end, straight).fill, expected);
    const LocalTrackBridge relaxed = bridge_local_track_by_regression(t, first, end);
    const double relaxed_rms = rms_error(relaxed.fill, expected);
    std::printf("straight blend %.3f mm, relaxing offsets %.3f mm (tau %g frames, %zu edge frames)\n",
                straight_rms * 1e3, relaxed_rms * 1e3, relaxed.edge_offset_decay_frames, relaxed.edge_frames);
    EXPECT_GT(relaxed.edge_offset_decay_frames, 0.0);
    EXPECT_LT(relaxed_rms, 0.8 * straight_rms);  // 0.86 vs 1.17 mm: what is left are the swings inside the gap
    // The fill still starts from the measured edge: its first frame within 1 mm of the last sample.
    EXPECT_LT((relaxed.fill.col(0) - truth.target.col(first - 1)).norm(), 1e-3);
}
