// Offline stance detection (src/balance/stance_phases.hpp): synthetic feet with known lift and
// landing frames, noise, a flicker, lost samples and a jump.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "balance_synthetic_walk.hpp"
#include "src/balance/stance_phases.hpp"
#include "test_support.hpp"

using namespace mimic;
using namespace mimic::balance;

namespace {

long diff(std::size_t a, std::size_t b) { return long(a) - long(b); }

}  // namespace

// A six-step walk at 120 Hz with 1 mm of marker noise: every stance of both feet found, its
// onset and end within 2 frames (17 ms) of the true ones, and the segments in the chapter-5 order.
TEST(StancePhases, SyntheticWalkWithNoiseFindsEveryStanceWithinTwoFrames) {
    std::size_t n = 0;
    const auto swings = test::straight_walk(120.0, 6, 0.5, n);
    const test::SyntheticFeet feet = test::synthetic_feet(n, 120.0, swings, 0.001);
    const StancePhases ph = detect_stance_phases(feet.left, feet.right, 120.0);
    ASSERT_EQ(ph.phase.size(), n);
    ASSERT_EQ(ph.left.size(), 4u);   // start + 3 landings
    ASSERT_EQ(ph.right.size(), 4u);
    EXPECT_EQ(ph.flight_frames, 0u);
    EXPECT_NEAR(ph.left_floor_z, 0.05, 0.002);
    std::size_t k[2] = {0, 0};
    long worst = 0;
    for (const test::SyntheticSwing& w : swings) {
        const auto& c = w.foot == 0 ? ph.left : ph.right;
        const ContactInterval before = c[k[w.foot]], after = c[k[w.foot] + 1];
        ++k[w.foot];
        EXPECT_LE(std::abs(diff(before.end, w.lift)), 2) << "lift of swing at " << w.lift;
        EXPECT_LE(std::abs(diff(after.begin, w.land)), 2) << "landing of swing at " << w.land;
        worst = std::max({worst, std::abs(diff(before.end, w.lift)), std::abs(diff(after.begin, w.land))});
    }
    std::printf("walk: worst onset/end error %ld frames at 120 Hz\n", worst);
    EXPECT_EQ(ph.left.front().begin, 0u);
    EXPECT_EQ(ph.left.back().end, n);

    // Segments: the left foot lifts first, so the robot stands on the right: START_RFSS, then
    // RFSS_TO_DSS, DSS_LFSS, LFSS_TO_DSS, DSS_RFSS, ... and the final double support DSS_END.
    std::vector<BasicSegment> order;
    for (std::size_t i = 0; i < n; ++i)
        if (i == 0 || ph.segment[i] != ph.segment[i - 1]) order.push_back(ph.segment[i]);
    const std::vector<BasicSegment> expected = {
        BasicSegment::start_rfss, BasicSegment::rfss_to_dss, BasicSegment::dss_lfss, BasicSegment::lfss_to_dss,
        BasicSegment::dss_rfss,   BasicSegment::rfss_to_dss, BasicSegment::dss_lfss, BasicSegment::lfss_to_dss,
        BasicSegment::dss_rfss,   BasicSegment::rfss_to_dss, BasicSegment::dss_lfss, BasicSegment::lfss_to_dss,
        BasicSegment::dss_end};
    ASSERT_EQ(order.size(), expected.size());
    for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], expected[i]) << basic_segment_name(order[i]);
    EXPECT_EQ(ph.phase[swings[0].lift + 10], SupportPhase::right_support);
}

// A flicker shorter than the minimum durations changes nothing: 3 frames (25 ms) of a stance foot
// jumping 8 cm up (a marker swap), and 6 frames (50 ms < 0.10 s) of a lifted foot touching down.
TEST(StancePhases, FlickersShorterThanTheMinimumDurationsAreIgnored) {
    const std::size_t n = 600;
    std::vector<test::SyntheticSwing> swings(1);
    swings[0].foot = 1, swings[0].lift = 200, swings[0].land = 500, swings[0].to = Eigen::Vector2d(0.3, -0.095);
    test::SyntheticFeet feet = test::synthetic_feet(n, 120.0, swings);
    for (std::size_t i = 100; i < 103; ++i) feet.left.position[i].z() += 0.08;
    // The right foot, lifted from 200 to 500, rises by 3 cm a frame to 15 cm, is held still in the
    // air from 300 to 400, and comes down for 6 frames on the way.
    for (std::size_t i = 200; i < 500; ++i)
        feet.right.position[i].z() = 0.05 + std::min({0.15, 0.03 * double(i - 199), 0.03 * double(500 - i)});
    for (std::size_t i = 300; i < 400; ++i) feet.right.position[i] = Eigen::Vector3d(0.1, -0.095, 0.20);
    for (std::size_t i = 340; i < 346; ++i) feet.right.position[i].z() = 0.05;
    const StancePhases ph = detect_stance_phases(feet.left, feet.right, 120.0);
    ASSERT_EQ(ph.left.size(), 1u);
    EXPECT_EQ(ph.left[0].begin, 0u);
    EXPECT_EQ(ph.left[0].end, n);
    ASSERT_EQ(ph.right.size(), 2u);
    EXPECT_LE(std::abs(diff(ph.right[0].end, 200)), 2);
    EXPECT_LE(std::abs(diff(ph.right[1].begin, 500)), 2);
}

// Lost samples (NaN and flagged invalid) hold the last valid one: no NaN anywhere, the stance kept.
TEST(StancePhases, InvalidSamplesAreHeldNeverNaN) {
    std::size_t n = 0;
    const auto swings = test::straight_walk(60.0, 4, 0.8, n);
    test::SyntheticFeet feet = test::synthetic_feet(n, 60.0, swings);
    feet.left.valid.assign(n, 1);
    for (std::size_t i = 10; i < 30; ++i) {
        feet.left.valid[i] = 0;
        feet.left.position[i] = Eigen::Vector3d::Constant(std::nan(""));
    }
    feet.right.position[0] = Eigen::Vector3d::Constant(std::nan(""));  // invalid by being NaN
    const StancePhases ph = detect_stance_phases(feet.left, feet.right, 60.0);
    for (std::size_t i = 0; i < n; ++i) {
        ASSERT_TRUE(std::isfinite(ph.left_height[i]) && std::isfinite(ph.left_speed[i])) << i;
        ASSERT_TRUE(std::isfinite(ph.right_height[i]) && std::isfinite(ph.right_speed[i])) << i;
    }
    ASSERT_FALSE(ph.left.empty());
    EXPECT_EQ(ph.left[0].begin, 0u);
    EXPECT_LE(std::abs(diff(ph.left[0].end, swings[0].lift)), 1);
    const std::vector<Eigen::Vector3d> held = held_positions(feet.left, n);
    EXPECT_EQ(held[20], held[9]);
}

// A two-footed jump forward (left lifts at 236, right at 241; left lands at 300, right at 305):
// detected as about 59 frames of flight, bridged so that the robot always stands: the right foot (which
// lifted last) stays down until the left lands, and its own landing is delayed to give it a
// 0.25 s swing after the jump.
TEST(StancePhases, AJumpIsBridgedAndTheRobotAlwaysHasASupport) {
    const std::size_t n = 600;
    std::vector<test::SyntheticSwing> swings(2);
    swings[0].foot = 0, swings[0].lift = 236, swings[0].land = 300, swings[0].to = Eigen::Vector2d(0.4, 0.095);
    swings[1].foot = 1, swings[1].lift = 241, swings[1].land = 305, swings[1].to = Eigen::Vector2d(0.4, -0.095);
    swings[0].height = swings[1].height = 0.25;
    const test::SyntheticFeet feet = test::synthetic_feet(n, 120.0, swings, 0.0005);
    const StancePhases ph = detect_stance_phases(feet.left, feet.right, 120.0);
    EXPECT_GT(ph.flight_frames, 50u);
    EXPECT_LT(ph.flight_frames, 65u);
    for (std::size_t i = 0; i < n; ++i) ASSERT_NE(ph.phase[i], SupportPhase::flight) << i;
    ASSERT_EQ(ph.left.size(), 2u);
    ASSERT_EQ(ph.right.size(), 2u);
    // The right foot's first stance reaches the left's landing; its swing then lasts 0.25 s.
    EXPECT_EQ(ph.right[0].end, ph.left[1].begin);
    EXPECT_EQ(ph.right[1].begin - ph.right[0].end, 30u);
    ASSERT_FALSE(ph.notes.empty());
    EXPECT_NE(ph.notes[0].find("bridged: the right foot stays down"), std::string::npos) << ph.notes[0];
    EXPECT_NE(ph.notes[0].find("delayed"), std::string::npos) << ph.notes[0];
}

// A run (single supports separated by flights): each flight goes to the foot that pushed off.
TEST(StancePhases, ARunBecomesAlternatingSingleSupports) {
    std::vector<test::SyntheticSwing> swings;
    // Stances of 0.25 s, flights of 0.1 s at 120 Hz: left swings 120..162 (lands as right lifts
    // + 12), etc. Right lifts at 150: flight 150..162.
    swings.push_back({0, 120, 162, Eigen::Vector2d(0.6, 0.095), 0.0, 0.15});
    swings.push_back({1, 150, 204, Eigen::Vector2d(1.2, -0.095), 0.0, 0.15});
    swings.push_back({0, 192, 246, Eigen::Vector2d(1.8, 0.095), 0.0, 0.15});
    const test::SyntheticFeet feet = test::synthetic_feet(480, 120.0, swings);
    const StancePhases ph = detect_stance_phases(feet.left, feet.right, 120.0);
    EXPECT_GT(ph.flight_frames, 15u);
    for (SupportPhase p : ph.phase) ASSERT_NE(p, SupportPhase::flight);
    bool ss_to_ss = false;
    for (BasicSegment s : ph.segment) ss_to_ss |= s == BasicSegment::rfss_to_lfss || s == BasicSegment::lfss_to_rfss;
    EXPECT_TRUE(ss_to_ss);
}

TEST(StancePhases, WritesTheStancesCsv) {
    std::size_t n = 0;
    const auto swings = test::straight_walk(60.0, 2, 0.4, n);
    const test::SyntheticFeet feet = test::synthetic_feet(n, 60.0, swings);
    const StancePhases ph = detect_stance_phases(feet.left, feet.right, 60.0);
    const std::string path = test::temp_dir("stances") + "/stances.csv";
    write_stances_csv(path, ph);
    const std::string text = test::slurp(path);
    EXPECT_EQ(text.rfind("frame,time,phase,segment\n0,0,DSS,START_RFSS\n", 0), 0u) << text.substr(0, 80);
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), long(n + 1));
    EXPECT_NE(text.find(",RFSS,RFSS_TO_DSS\n"), std::string::npos);
}
