// MarkerTake storage and gap statistics.
#include <cmath>

#include <gtest/gtest.h>

#include "formats/marker_take.hpp"

using mimic::MarkerTake;

TEST(MarkerTake, StartsMissingAndStoresFrameMajor) {
    MarkerTake take({"A", "B"}, 100.0, 3);
    EXPECT_EQ(take.frame_count(), 3u);
    EXPECT_EQ(take.marker_count(), 2u);
    EXPECT_FALSE(take.visible(0, 0));
    take.at(1, 1) = Eigen::Vector3d(1, 2, 3);
    EXPECT_TRUE(take.visible(1, 1));
    EXPECT_EQ(take.positions()[(1 * 2 + 1) * 3 + 2], 3.0);
    EXPECT_DOUBLE_EQ(take.duration_s(), 0.02);
    EXPECT_EQ(take.find("B"), 1);
    EXPECT_EQ(take.find("C"), -1);
}

TEST(MarkerTake, GapStatsCountLongestRun) {
    MarkerTake take({"A"}, 10.0, 6);
    for (int f : {0, 3}) take.at(f, 0) = Eigen::Vector3d::Zero();
    auto s = mimic::gap_stats(take, 0);
    EXPECT_EQ(s.missing_frames, 4u);
    EXPECT_EQ(s.longest_gap_frames, 2u);
    EXPECT_DOUBLE_EQ(s.missing_fraction, 4.0 / 6.0);
}
