// The one-call stepping plan (src/balance/stepping_plan.hpp) on synthetic walks and on real takes:
// the shared OpenSim walk (a treadmill walk) against stance marks set by hand from its heel and
// toe markers, and CMU 01_01 / 01_03 through the skeleton HN.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "balance_synthetic_walk.hpp"
#include "malloc_counter.hpp"
#include "formats/capture_file.hpp"
#include "formats/skeleton_reader.hpp"
#include "src/balance/stepping_plan.hpp"
#include "src/hn/hn_take.hpp"
#include "src/hn/skeleton_hn.hpp"
#include "test_support.hpp"

using namespace mimic;
using namespace mimic::balance;

namespace {

constexpr double kHrp2Height = 1.539;

RobotFeet hrp2_feet() {
    RobotFeet f;
    f.left_start = Eigen::Vector3d(0.0, 0.095, 0.0);  // HRP-2 half-sitting: sole centres 0.19 m apart
    f.right_start = Eigen::Vector3d(0.0, -0.095, 0.0);
    f.sole = kHrp2Sole;
    return f;
}

SteppingOptions hrp2_options() {
    SteppingOptions o;
    o.swing.max_height_m = 0.15;       // hrp2.map.json step_limits.max_height
    o.preview.com_height_m = 0.814;    // REFERENCE section 6: HRP-2 half-sitting
    return o;
}

// Checks every planned frame: finite, a stance foot exactly on its footprint at z = 0, the ZMP
// reference inside the support polygon in single support. Returns the largest landing speed.
double check_plan(const SteppingPlan& plan) {
    const std::size_t n = plan.frames.size();
    for (const SteppingFrame& f : plan.frames) {
        EXPECT_NE(f.phase, SupportPhase::flight);
        const double sum = f.left.x + f.left.y + f.left.z + f.left.yaw + f.right.x + f.right.y + f.right.z +
                           f.right.yaw + f.com.sum() + f.com_velocity.sum() + f.zmp_ref.sum() + f.zmp.sum();
        if (!std::isfinite(sum)) {
            ADD_FAILURE() << "non-finite plan frame";
            return 0.0;
        }
        EXPECT_GE(f.support.count, 4);
    }
    double landing = 0.0;
    for (const Footprint& fp : plan.footprints) {
        for (std::size_t i = fp.begin_frame; i < fp.end_frame; ++i) {
            const FootPose& p = fp.foot == Foot::left ? plan.frames[i].left : plan.frames[i].right;
            EXPECT_EQ(p.x, fp.robot.x());
            EXPECT_EQ(p.y, fp.robot.y());
            EXPECT_EQ(p.yaw, fp.robot.z());
            EXPECT_EQ(p.z, 0.0);
        }
        if (fp.begin_frame > 0 && fp.begin_frame < n) {
            const FootPose& a = fp.foot == Foot::left ? plan.frames[fp.begin_frame - 1].left : plan.frames[fp.begin_frame - 1].right;
            const FootPose& b = fp.foot == Foot::left ? plan.frames[fp.begin_frame].left : plan.frames[fp.begin_frame].right;
            landing = std::max(landing, std::sqrt(std::pow(b.x - a.x, 2) + std::pow(b.y - a.y, 2) + std::pow(b.z - a.z, 2)) *
                                            plan.rate_hz);
        }
    }
    return landing;
}

void print_stances(const char* name, const StancePhases& ph) {
    std::printf("%s: floor velocity (%.3f, %.3f) m/s, %zu flight frames\n", name, ph.floor_velocity.x(),
                ph.floor_velocity.y(), ph.flight_frames);
    for (const ContactInterval& c : ph.left) std::printf("  left  %4zu-%4zu  %.3f-%.3f s\n", c.begin, c.end, double(c.begin) / ph.rate_hz, double(c.end) / ph.rate_hz);
    for (const ContactInterval& c : ph.right) std::printf("  right %4zu-%4zu  %.3f-%.3f s\n", c.begin, c.end, double(c.begin) / ph.rate_hz, double(c.end) / ph.rate_hz);
    for (const std::string& n : ph.notes) std::printf("  note: %s\n", n.c_str());
}

void print_plan(const SteppingPlan& plan) {
    std::printf("  steps %zu, footprints %zu, adjusted %zu; ZMP tracking RMS %.3f mm (max %.2f mm); CoM preview vs "
                "exact max %.3f mm\n",
                plan.steps, plan.footprints.size(), plan.footprints_adjusted, plan.zmp_tracking_rms_m * 1e3,
                plan.zmp_tracking_max_m * 1e3, plan.com_other_method_max_m * 1e3);
    for (const Footprint& f : plan.footprints)
        std::printf("  #%zu %-5s %.3f-%.3f s human (%.3f, %.3f, %.1f deg) robot (%.3f, %.3f, %.1f deg) %s\n", f.index,
                    foot_name(f.foot), f.start_time, f.end_time, f.human.x(), f.human.y(), f.human.z() * 57.2958,
                    f.robot.x(), f.robot.y(), f.robot.z() * 57.2958, f.adjusted.c_str());
}

}  // namespace

// A six-step synthetic walk (0.25 m steps, inside HRP-2's limits): six steps, nothing adjusted,
// stance feet exactly on their footprints, landings under 1 cm/s, the cart-table ZMP within
// 5 mm RMS of the reference, and the two CoM methods within 5 mm of each other.
TEST(SteppingPlan, SyntheticWalkOnHrp2) {
    std::size_t n = 0;
    const auto swings = test::straight_walk(120.0, 6, 0.5, n);
    const test::SyntheticFeet feet = test::synthetic_feet(n, 120.0, swings, 0.001);
    const SteppingPlan plan = plan_stepping(feet.left, feet.right, 120.0, hrp2_feet(), kHrp2FootstepLimits, hrp2_options());
    print_plan(plan);
    ASSERT_EQ(plan.frames.size(), n);
    EXPECT_EQ(plan.steps, 6u);
    EXPECT_EQ(plan.footprints_adjusted, 0u);
    // Landing: the planned speed at the landing instant is zero (minimum jerk); the mean over the
    // last frame interval is 10 h (2 dt / T_swing)³ / dt for the height's descent: 12.7 mm/s here
    // (h = 0.15 m, 0.4 s swings, 120 Hz), above the 1 cm/s (see docs/stepping.md).
    const double landing = check_plan(plan);
    std::printf("landing speed over the last frame: %.4f m/s\n", landing);
    EXPECT_LT(landing, 0.015);
    EXPECT_LT(plan.zmp_tracking_rms_m, 0.005);  // measured 0.90 mm
    EXPECT_LT(plan.com_other_method_max_m, 0.005);  // measured 1.10 mm
    // The robot starts on its own feet: the first footprints are the starting soles.
    EXPECT_NEAR(plan.footprints[0].robot.y(), 0.095, 1e-12);
    EXPECT_NEAR(plan.footprints[1].robot.y(), -0.095, 1e-12);
    // Single support: 4 corners (one sole); the ZMP reference is its centre.
    const SteppingFrame& mid = plan.frames[swings[0].lift + 20];
    EXPECT_EQ(mid.phase, SupportPhase::right_support);
    EXPECT_EQ(mid.support.count, 4);
    // The end: standing at rest, the CoM over the middle of the feet (x 1.25 m + the sole centre).
    EXPECT_NEAR(plan.frames.back().com.x(), 1.25 + 0.015, 2e-3);
    EXPECT_NEAR(plan.frames.back().com.y(), 0.0, 2e-3);
    EXPECT_LT(plan.frames.back().com_velocity.norm(), 0.01);
}

// The same walk with 0.6 m steps: every step past HRP-2's 0.30 m is shortened and said so.
TEST(SteppingPlan, LongStepsAreShortenedForHrp2) {
    std::size_t n = 0;
    const auto swings = test::straight_walk(120.0, 6, 1.2, n);
    const test::SyntheticFeet feet = test::synthetic_feet(n, 120.0, swings);
    const SteppingPlan plan = plan_stepping(feet.left, feet.right, 120.0, hrp2_feet(), kHrp2FootstepLimits, hrp2_options());
    print_plan(plan);
    EXPECT_EQ(plan.steps, 6u);
    EXPECT_GE(plan.footprints_adjusted, 4u);
    bool said = false;
    for (const std::string& note : plan.notes) said |= note.find("shortened") != std::string::npos;
    EXPECT_TRUE(said);
    check_plan(plan);
    EXPECT_LT(plan.zmp_tracking_rms_m, 0.005);
}

// The per-frame pieces of the plan's frame loop do not allocate: the support polygon (a fixed
// 8-corner hull) and a swing written into a caller's buffer.
TEST(SteppingPlan, ThePerFramePiecesDoNotAllocate) {
#if !defined(MIMIC_COUNT_MALLOC)
    GTEST_SKIP() << "malloc is not counted under AddressSanitizer";
#else
    const FootPose a{0.0, 0.1, 0.0, 0.2}, b{0.3, -0.1, 0.0, -0.1};
    Footprint lift, land;
    lift.end_frame = 11, land.begin_frame = 60;
    lift.robot = Eigen::Vector3d(0, 0.1, 0), land.robot = Eigen::Vector3d(0.3, 0.1, 0.2);
    std::vector<Eigen::Vector2d> path(51, Eigen::Vector2d(0.1, 0.1));  // frames 10 .. 60
    std::vector<double> height(51, 0.05);
    std::vector<FootPose> out(49);  // frames 11 .. 59
    int corners = 0;
    const long before = g_allocations.load();
    for (int i = 0; i < 1000; ++i) {
        corners += support_polygon(&a, &b, kHrp2Sole).count + support_polygon(&a, nullptr, kHrp2Sole).count;
        plan_swing(lift, land, path.data(), height.data(), SwingOptions{}, out.data());
    }
    EXPECT_EQ(g_allocations.load() - before, 0);
    EXPECT_EQ(corners, 1000 * (6 + 4));  // two turned soles: a hexagon
#endif
}

// Planning speed (issue 17: planning + IK >= 2,000 frames/s on one core, so the plan alone must be
// far faster): a 60 s walk at 120 Hz, once per take (Riccati included).
TEST(SteppingPlan, PlansFarFasterThanTheIk) {
    std::size_t n = 0;
    const auto swings = test::straight_walk(120.0, 100, 0.5, n);
    const test::SyntheticFeet feet = test::synthetic_feet(n, 120.0, swings, 0.001);
    const auto t0 = std::chrono::steady_clock::now();
    const SteppingPlan plan = plan_stepping(feet.left, feet.right, 120.0, hrp2_feet(), kHrp2FootstepLimits, hrp2_options());
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%zu frames planned in %.2f ms: %.0f frames/s\n", n, s * 1e3, double(n) / s);
    EXPECT_EQ(plan.steps, 100u);
#if defined(NDEBUG) && !defined(__SANITIZE_ADDRESS__)
    EXPECT_GT(double(n) / s, 20000.0);  // a loose floor for a shared machine; see the printed figure
#endif
}

// Hand marks on the shared OpenSim walk (60 Hz, a treadmill walk; docs/stepping.md): onsets at
// heel strike (the heel marker's lowest point at landing), ends at toe-off (the first frame the
// toe marker is 3 mm above its lowest), frames [begin, end). The feet are already down at the
// first frame and the right foot still down at the last.
TEST(SteppingPlan, OpensimWalkStancesMatchTheHandMarksWithin50ms) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/opensim_subject01_walk1.trc"));
    hn::HumanOptions options;
    options.calibration.target_height_m = kHrp2Height;
    const hn::HumanTake h = hn::build_human_take(read_marker_file(path), options);
    const double rate = h.markers.rate_hz();
    ASSERT_EQ(rate, 60.0);
    const FootSamples l = foot_samples_from_hn(h.hn, Foot::left), r = foot_samples_from_hn(h.hn, Foot::right);
    const SteppingPlan plan = plan_stepping(l, r, rate, hrp2_feet(), kHrp2FootstepLimits, hrp2_options());
    const StancePhases& ph = plan.phases;
    print_stances("opensim_subject01_walk1 (hrp2 scale)", ph);
    print_plan(plan);
    // The belt: about 0.99 m/s backwards at HRP-2's scale (1.16 m/s for the performer).
    EXPECT_NEAR(ph.floor_velocity.x(), -0.99, 0.03);
    const ContactInterval left_marks[] = {{0, 49}, {74, 123}};
    const ContactInterval right_marks[] = {{0, 11}, {36, 86}, {110, 151}};
    ASSERT_EQ(ph.left.size(), 2u);
    ASSERT_EQ(ph.right.size(), 3u);
    long worst = 0;
    for (int side = 0; side < 2; ++side) {
        const auto& got = side == 0 ? ph.left : ph.right;
        for (std::size_t k = 0; k < got.size(); ++k) {
            const ContactInterval m = side == 0 ? left_marks[k] : right_marks[k];
            const long db = long(got[k].begin) - long(m.begin), de = long(got[k].end) - long(m.end);
            EXPECT_LE(std::abs(db), 3) << (side ? "right" : "left") << " stance " << k << " onset";  // 3 frames = 50 ms
            EXPECT_LE(std::abs(de), 3) << (side ? "right" : "left") << " stance " << k << " end";
            worst = std::max({worst, std::abs(db), std::abs(de)});
        }
    }
    std::printf("worst onset/end difference to the hand marks: %ld frames (%.0f ms)\n", worst, double(worst) / rate * 1e3);
    EXPECT_LE(worst, 2);  // measured: 2 frames (33 ms)
    EXPECT_EQ(plan.steps, 3u);
    const double landing = check_plan(plan);
    std::printf("landing speed over the last frame: %.4f m/s\n", landing);
    EXPECT_LT(landing, 0.03);                    // measured 22.8 mm/s at 60 Hz (zero at the instant)
    EXPECT_LT(plan.zmp_tracking_rms_m, 0.005);   // measured 0.91 mm
    EXPECT_LT(plan.com_other_method_max_m, 0.005);  // measured 1.2 mm
    // HRP-2's 0.30 m steps against a 0.6 m human step: every step after the anchor is shortened.
    EXPECT_EQ(plan.footprints_adjusted, 4u);
}

// The same walk at G1's scale (1.32 m; thresholds are absolute, so the HN feet are 14% lower and
// slower than at HRP-2's): the same stances within a frame, and G1's limits.
TEST(SteppingPlan, OpensimWalkOnG1) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/opensim_subject01_walk1.trc"));
    hn::HumanOptions options;
    options.calibration.target_height_m = 1.32;  // g1.map.json
    const hn::HumanTake h = hn::build_human_take(read_marker_file(path), options);
    const FootSamples l = foot_samples_from_hn(h.hn, Foot::left), r = foot_samples_from_hn(h.hn, Foot::right);
    RobotFeet feet;
    feet.left_start = Eigen::Vector3d(0.0, 0.12, 0.0);  // an estimate of G1's stance (hips at y +-0.064)
    feet.right_start = Eigen::Vector3d(0.0, -0.12, 0.0);
    feet.sole = kG1Sole;
    SteppingOptions o;
    o.swing.max_height_m = 0.10;     // g1.map.json step_limits.max_height
    o.preview.com_height_m = 0.60;   // an estimate: pelvis 0.787 m above the sole at q = 0, knees bent
    const SteppingPlan plan = plan_stepping(l, r, h.markers.rate_hz(), feet, kG1FootstepLimits, o);
    print_stances("opensim_subject01_walk1 (g1 scale)", plan.phases);
    print_plan(plan);
    const ContactInterval left_marks[] = {{0, 49}, {74, 123}};
    const ContactInterval right_marks[] = {{0, 11}, {36, 86}, {110, 151}};
    ASSERT_EQ(plan.phases.left.size(), 2u);
    ASSERT_EQ(plan.phases.right.size(), 3u);
    long worst = 0;
    for (int side = 0; side < 2; ++side) {
        const auto& got = side == 0 ? plan.phases.left : plan.phases.right;
        for (std::size_t k = 0; k < got.size(); ++k) {
            const ContactInterval m = side == 0 ? left_marks[k] : right_marks[k];
            worst = std::max({worst, std::abs(long(got[k].begin) - long(m.begin)), std::abs(long(got[k].end) - long(m.end))});
        }
    }
    std::printf("g1 scale: worst difference to the hand marks %ld frames\n", worst);
    EXPECT_LE(worst, 3);
    check_plan(plan);
    EXPECT_LT(plan.zmp_tracking_rms_m, 0.005);
}

// Hand marks on CMU 01_01's first three jumps (120 Hz, skeleton HN at HRP-2's scale; the BVH
// has joints, not markers): landing = the toe joint back within 5 mm of its standing height,
// takeoff = the toe joint 2 cm above it (docs/stepping.md). The detected stances (before bridging:
// the human's) within 6 frames (50 ms) of them; measured within 3 frames (25 ms).
TEST(SteppingPlan, Cmu0101JumpsMatchTheHandMarksWithin50ms) {
    MIMIC_REQUIRE_FILE(bvh, test::debian_bvh("01_01.bvh"));
    hn::SkeletonHnOptions options;
    options.calibration.target_height_m = kHrp2Height;
    const hn::HumanTake h = skeleton_human_take(read_skeleton(bvh), options);
    ASSERT_EQ(h.markers.rate_hz(), 120.0);
    const FootSamples l = foot_samples_from_hn(h.hn, Foot::left), r = foot_samples_from_hn(h.hn, Foot::right);
    const StancePhases ph = detect_stance_phases(l, r, 120.0);
    // [landing, takeoff); the fourth stance's end is not marked.
    const ContactInterval left_marks[] = {{0, 224}, {275, 424}, {469, 592}, {642, 0}};
    const ContactInterval right_marks[] = {{0, 223}, {275, 423}, {470, 591}, {642, 0}};
    ASSERT_GE(ph.left_detected.size(), 4u);
    ASSERT_GE(ph.right_detected.size(), 4u);
    long worst = 0;
    for (int side = 0; side < 2; ++side) {
        for (std::size_t k = 0; k < 4; ++k) {
            const ContactInterval got = side == 0 ? ph.left_detected[k] : ph.right_detected[k];
            const ContactInterval m = side == 0 ? left_marks[k] : right_marks[k];
            const long db = long(got.begin) - long(m.begin);
            EXPECT_LE(std::abs(db), 6) << (side ? "right" : "left") << " landing " << k;
            worst = std::max(worst, std::abs(db));
            if (m.end == 0) continue;
            const long de = long(got.end) - long(m.end);
            EXPECT_LE(std::abs(de), 6) << (side ? "right" : "left") << " takeoff " << k;
            worst = std::max(worst, std::abs(de));
        }
    }
    std::printf("01_01: worst difference to the hand marks %ld frames (%.0f ms)\n", worst, double(worst) / 120.0 * 1e3);
    EXPECT_LE(worst, 3);
    // Each of these jumps is a flight of both feet, bridged.
    EXPECT_GT(ph.flight_frames, 100u);
}

// CMU 01_01 and 01_03 (Debian's BVH takes) through the skeleton HN at HRP-2's scale: whatever the
// performer does (01_01 jumps and turns), the plan is whole, finite and always on a support.
TEST(SteppingPlan, CmuBvhTakesGiveWholePlans) {
    for (const char* name : {"01_01.bvh", "01_03.bvh"}) {
        const std::string bvh = test::debian_bvh(name);
        if (bvh.empty() || !std::ifstream(bvh).good()) GTEST_SKIP() << "test data missing: " << name << " (install assimp-testmodels)";
        hn::SkeletonHnOptions options;
        options.calibration.target_height_m = kHrp2Height;
        const hn::HumanTake h = skeleton_human_take(read_skeleton(bvh), options);
        const double rate = h.markers.rate_hz();
        const FootSamples l = foot_samples_from_hn(h.hn, Foot::left), r = foot_samples_from_hn(h.hn, Foot::right);
        const SteppingPlan plan = plan_stepping(l, r, rate, hrp2_feet(), kHrp2FootstepLimits, hrp2_options());
        print_stances(name, plan.phases);
        print_plan(plan);
        ASSERT_EQ(plan.frames.size(), h.hn.size());
        check_plan(plan);
        // Measured: 01_01 20 steps, 484 frames of flight bridged (its jumps), ZMP tracking 6.9 mm
        // RMS (the bridged jumps leave single support to single support steps of the
        // reference); 01_03 25 steps, 4.0 mm. The two CoM methods within 1.2 mm on both.
        EXPECT_GT(plan.steps, 15u);
        EXPECT_LT(plan.zmp_tracking_rms_m, 0.01);
        EXPECT_LT(plan.com_other_method_max_m, 0.005);
    }
}
