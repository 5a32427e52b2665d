// Footprints (src/balance/footprints.hpp): placed from the stances, made feasible for the robot
// with every adjustment reported.
#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "balance_synthetic_walk.hpp"
#include "src/balance/footprints.hpp"
#include "test_support.hpp"

using namespace mimic;
using namespace mimic::balance;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Footprint print(Foot foot, std::size_t begin, double x, double y, double yaw) {
    Footprint f;
    f.foot = foot, f.begin_frame = begin, f.end_frame = begin + 10;
    f.human = f.robot = Eigen::Vector3d(x, y, yaw);
    return f;
}

// The robot's start: both feet at x = 0, then one landing footprint of the left foot.
std::vector<Footprint> start_and(double x, double y, double yaw) {
    return {print(Foot::left, 0, 0.0, 0.095, 0.0), print(Foot::right, 0, 0.0, -0.095, 0.0),
            print(Foot::left, 20, x, y, yaw)};
}

}  // namespace

TEST(Footprints, OnePerStanceAtTheMeanOfTheHumanFootPlusTheOffset) {
    std::size_t n = 0;
    const auto swings = test::straight_walk(120.0, 4, 0.4, n);
    const test::SyntheticFeet feet = test::synthetic_feet(n, 120.0, swings, 0.001);
    const StancePhases ph = detect_stance_phases(feet.left, feet.right, 120.0);
    const auto lp = held_positions(feet.left, n), rp = held_positions(feet.right, n);
    FootprintPlacement place;
    place.left_offset = place.right_offset = Eigen::Vector3d(0.01, -0.02, 0.0);  // in the foot's frame (yaw 0 here)
    const std::vector<Footprint> fp = human_footprints(ph, lp, feet.left.forward, rp, feet.right.forward, place);
    ASSERT_EQ(fp.size(), 6u);  // 3 stances each
    EXPECT_EQ(fp[0].foot, Foot::left);
    EXPECT_EQ(fp[1].foot, Foot::right);
    EXPECT_EQ(fp[2].foot, Foot::left);  // the left steps first
    // Left: 0, 0.2, 0.6; right: 0, 0.4, 0.6 (half-stride first and last steps).
    const double lx[] = {0.0, 0.2, 0.6}, rx[] = {0.0, 0.4, 0.6};
    std::size_t li = 0, ri = 0;
    for (const Footprint& f : fp) {
        const double x = f.foot == Foot::left ? lx[li++] : rx[ri++];
        // 1 mm noise averaged over the stance; the detected stance includes up to 2 frames of the
        // swing (8 mm a frame), which moves the mean by up to 1.4 mm.
        EXPECT_NEAR(f.human.x(), x, 0.002) << f.index;
        EXPECT_NEAR(f.human.y(), f.foot == Foot::left ? 0.095 : -0.095, 0.001);
        EXPECT_NEAR(f.human.z(), 0.0, 1e-3);
        EXPECT_NEAR(f.robot.x() - f.human.x(), 0.01, 1e-12);
        EXPECT_NEAR(f.robot.y() - f.human.y(), -0.02, 1e-12);
        EXPECT_NEAR(f.start_time, double(f.begin_frame) / 120.0, 1e-12);
    }
}

// A 0.5 m step on HRP-2 (max 0.30 m forward): shortened to 0.30 m, and said.
TEST(Footprints, ATooLongStepIsShortenedAndReported) {
    std::vector<Footprint> fp = start_and(0.5, 0.095, 0.0);
    EXPECT_EQ(make_feasible(fp, kHrp2FootstepLimits, kHrp2Sole), 1u);
    EXPECT_NEAR(fp[2].robot.x(), 0.30, 1e-12);
    EXPECT_NEAR(fp[2].robot.y(), 0.095, 1e-12);
    EXPECT_NE(fp[2].adjusted.find("step 0.500 m forward > max 0.300 m: shortened"), std::string::npos) << fp[2].adjusted;
    EXPECT_TRUE(fp[0].adjusted.empty() && fp[1].adjusted.empty());
    // Backward: 0.25 m back, max 0.15 m.
    fp = start_and(-0.25, 0.095, 0.0);
    make_feasible(fp, kHrp2FootstepLimits, kHrp2Sole);
    EXPECT_NEAR(fp[2].robot.x(), -0.15, 1e-12);
    EXPECT_NE(fp[2].adjusted.find("backward"), std::string::npos);
}

// A left foot landing to the right of the right foot (crossing, width -0.045 m): put back on its
// side at the minimum width; a too-wide one narrowed.
TEST(Footprints, CrossingFeetArePushedApart) {
    std::vector<Footprint> fp = start_and(0.1, -0.14, 0.0);
    EXPECT_EQ(make_feasible(fp, kHrp2FootstepLimits, kHrp2Sole), 1u);
    EXPECT_NEAR(fp[2].robot.y(), -0.095 + 0.16, 1e-12);
    EXPECT_NEAR(fp[2].robot.x(), 0.1, 1e-12);
    EXPECT_NE(fp[2].adjusted.find("(crossing) < min 0.160 m: pushed apart"), std::string::npos) << fp[2].adjusted;
    EXPECT_FALSE(soles_overlap(fp[2].robot, fp[1].robot, kHrp2Sole));
    fp = start_and(0.1, 0.40, 0.0);
    make_feasible(fp, kHrp2FootstepLimits, kHrp2Sole);
    EXPECT_NEAR(fp[2].robot.y(), -0.095 + 0.35, 1e-12);
    EXPECT_NE(fp[2].adjusted.find("narrowed"), std::string::npos);
}

// A 50 deg turn against a 30 deg limit: clamped to 30 deg; measured in the support foot's frame.
TEST(Footprints, YawChangeIsClamped) {
    std::vector<Footprint> fp = start_and(0.1, 0.095, 50 * kDeg);
    EXPECT_EQ(make_feasible(fp, kHrp2FootstepLimits, kHrp2Sole), 1u);
    EXPECT_NEAR(fp[2].robot.z(), 30 * kDeg, 1e-4);
    EXPECT_NE(fp[2].adjusted.find("yaw change 50.0 deg > max 30.0 deg: clamped"), std::string::npos) << fp[2].adjusted;
    // Turned support: the right foot at 90 deg; a left landing 0.2 m ahead of it (along +y) and
    // 0.2 m to its left (-x) is inside every limit.
    std::vector<Footprint> turned = {print(Foot::right, 0, 0.0, 0.0, 90 * kDeg), print(Foot::left, 20, -0.2, 0.2, 90 * kDeg)};
    EXPECT_EQ(make_feasible(turned, kHrp2FootstepLimits, kHrp2Sole), 0u);
    EXPECT_TRUE(turned[1].adjusted.empty()) << turned[1].adjusted;
}

// With a small minimum width (0.10 m) the 0.136 m wide HRP-2 soles would overlap: pushed out in
// 1 mm steps until they do not.
TEST(Footprints, OverlappingSolesArePushedOut) {
    EXPECT_TRUE(soles_overlap({0, 0, 0}, {0.05, 0.1, 0}, kHrp2Sole));
    EXPECT_FALSE(soles_overlap({0, 0, 0}, {0.05, 0.137, 0}, kHrp2Sole));
    EXPECT_TRUE(soles_overlap({0, 0, 0}, {0.0, 0.137, 0.5}, kHrp2Sole));  // a turned sole's corner
    FootstepLimits narrow = kHrp2FootstepLimits;
    narrow.min_width_m = 0.10;
    std::vector<Footprint> fp = start_and(0.05, -0.095 + 0.11, 0.0);
    EXPECT_EQ(make_feasible(fp, narrow, kHrp2Sole), 1u);
    EXPECT_FALSE(soles_overlap(fp[2].robot, fp[1].robot, kHrp2Sole));
    EXPECT_NEAR(fp[2].robot.y() - fp[1].robot.y(), 0.136, 0.0011);
    EXPECT_NE(fp[2].adjusted.find("soles overlapped: pushed out by 0.02"), std::string::npos) << fp[2].adjusted;
}

// Only the first footprint is the anchor: the other foot's first one is checked against it.
TEST(Footprints, TheSecondStartingFootprintIsCheckedLikeAStep) {
    std::vector<Footprint> fp = {print(Foot::left, 0, 0.0, 0.0, 0.0), print(Foot::right, 0, 0.0, -0.05, 0.0)};
    EXPECT_EQ(make_feasible(fp, kHrp2FootstepLimits, kHrp2Sole), 1u);
    EXPECT_EQ(fp[0].robot, Eigen::Vector3d(0.0, 0.0, 0.0));
    EXPECT_TRUE(fp[0].adjusted.empty());
    EXPECT_NEAR(fp[1].robot.y(), -0.16, 1e-12);
}

// The placement maps the human's first footprints (here 1 m away, turned 90 deg, 20 cm staggered,
// with 10 deg of toe-out) onto the robot's starting soles: their middle and mean yaw exactly, the
// lateral distance and yaw of each foot exactly, the stagger kept.
TEST(Footprints, PlacementFromTheStartCarriesTheGaitRigidly) {
    constexpr double d = kDeg;
    const Eigen::Vector3d hl(1.0 - 0.09, 2.1, 100 * d), hr(1.0 + 0.09, 1.9, 80 * d);  // facing +y
    const Eigen::Vector3d rl(0.0, 0.095, 0.0), rr(0.0, -0.095, 0.0);
    const FootprintPlacement p = placement_from_start(hl, hr, rl, rr);
    EXPECT_NEAR(p.human_to_robot.z(), -90 * d, 1e-12);
    const Eigen::Vector3d l = place_footprint(hl, Foot::left, p), r = place_footprint(hr, Foot::right, p);
    EXPECT_NEAR(l.z(), 0.0, 1e-12);
    EXPECT_NEAR(r.z(), 0.0, 1e-12);
    EXPECT_NEAR(l.y(), 0.095, 1e-12);
    EXPECT_NEAR(r.y(), -0.095, 1e-12);
    EXPECT_NEAR(l.x() - r.x(), 0.2, 1e-12);  // the left was 0.2 m ahead (along +y) and still is
    EXPECT_NEAR(0.5 * (l.x() + r.x()), 0.0, 1e-12);
    // A later left footprint 0.5 m further along the human's +y lands 0.5 m further along +x.
    const Eigen::Vector3d later = place_footprint(Eigen::Vector3d(hl.x(), hl.y() + 0.5, hl.z()), Foot::left, p);
    EXPECT_NEAR(later.x() - l.x(), 0.5, 1e-12);
    EXPECT_NEAR(later.y() - l.y(), 0.0, 1e-12);
}

// The named defaults keep their feet apart by more than a sole width.
TEST(Footprints, RobotDefaultsAreConsistent) {
    EXPECT_GT(kHrp2FootstepLimits.min_width_m, kHrp2Sole.width);
    EXPECT_GT(kG1FootstepLimits.min_width_m, kG1Sole.width);
    EXPECT_GT(kH1FootstepLimits.min_width_m, kH1Sole.width);
    for (const FootstepLimits& l : {kHrp2FootstepLimits, kG1FootstepLimits, kH1FootstepLimits}) {
        EXPECT_LT(l.min_width_m, l.max_width_m);
        EXPECT_GT(l.max_forward_m, l.max_backward_m);
    }
}

TEST(Footprints, WritesTheFootprintsCsv) {
    std::vector<Footprint> fp = start_and(0.5, 0.095, 0.0);
    make_feasible(fp, kHrp2FootstepLimits, kHrp2Sole);
    for (std::size_t i = 0; i < fp.size(); ++i) fp[i].index = i;
    const std::string path = test::temp_dir("footprints") + "/footprints.csv";
    write_footprints_csv(path, fp);
    const std::string text = test::slurp(path);
    EXPECT_EQ(text.rfind("index,foot,start_time,end_time,human_x,human_y,human_yaw,robot_x,robot_y,robot_yaw,adjusted\n"
                         "0,left,0,0,0,0.095,0,0,0.095,0,\"\"\n",
                         0),
              0u)
        << text;
    EXPECT_NE(text.find("2,left,0,0,0.5,0.095,0,0.3,0.095,0,\"step 0.500 m forward"), std::string::npos) << text;
}
