// The feet-fixed retargeting on real takes (../shared/data/mocap), on the built-in hrp2 and on
// Unitree G1: every output file written, no NaN, no joint limit violation, and the tracking
// quality of the thesis's table 4.1 (issue 5's must-show list).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "formats/format_error.hpp"
#include "formats/marker_writers.hpp"
#include "formats/motion_csv.hpp"
#include "formats/skeleton_reader.hpp"
#include "src/hn/marker_placement.hpp"
#include "src/hn/synthetic_markers.hpp"
#include "src/hn/skeleton_map.hpp"
#include "src/pipeline/retarget_take.hpp"
#include "tests/test_support.hpp"

namespace {

using namespace mimic;
using namespace mimic::retarget;
using namespace mimic::pipeline;
namespace fs = std::filesystem;

const RobotSetup& hrp2() {
    static const RobotSetup s = load_robot_setup("hrp2", "", "");
    return s;
}

const RobotSetup* g1() {
    static const std::unique_ptr<RobotSetup> s = []() -> std::unique_ptr<RobotSetup> {
        const std::string urdf = test::data_file("robots/unitree_g1/g1_29dof_rev_1_0.urdf");
        if (urdf.empty()) return nullptr;
        return std::make_unique<RobotSetup>(load_robot_setup(urdf, test::source_dir() + "/samples/robots/g1.map.json", ""));
    }();
    return s.get();
}

struct TakeRun {
    RetargetSummary summary;
    fs::path dir;
    nlohmann::json metrics;
    RobotMotion motion;
};

// These tests measure the feet-fixed retargeting (thesis chapter 4); the stepping one is
// tests/retarget_stepping_test.cpp.
RetargetOptions feet_fixed_options() {
    RetargetOptions o;
    o.mode = BalanceMode::feet_fixed;
    return o;
}

TakeRun run(const std::string& take, const RobotSetup& setup, const std::string& tag) {
    TakeRun r;
    r.dir = test::temp_dir("retarget_" + tag);
    r.summary = retarget_take(take, setup, feet_fixed_options(), r.dir);
    std::ifstream(r.dir / "metrics.json") >> r.metrics;
    r.motion = read_motion_csv((r.dir / "motion.csv").string());
    return r;
}

// Issue 16: a ZMP margin only where the ZMP is defined (the feet carry a tenth of the weight).
// tracking.csv leaves the ZMP cells empty on the frames left out, exactly frames_unloaded of
// them, and the margins it shows are never below metrics.json's min_margin_m (null when no frame
// has a ZMP). Before, those frames showed 0 (a ZMP on the polygon's edge).
void expect_zmp_only_where_defined(const TakeRun& r) {
    std::ifstream csv(r.dir / "tracking.csv");
    std::string line;
    ASSERT_TRUE(std::getline(csv, line));
    ASSERT_TRUE(line.ends_with(",zmp_x,zmp_y,zmp_margin_m")) << line;
    int left_out = 0, shown = 0;
    double lowest = std::numeric_limits<double>::infinity();
    while (std::getline(csv, line)) {
        if (line.ends_with(",,,")) {
            ++left_out;
            continue;
        }
        ++shown;
        lowest = std::min(lowest, std::stod(line.substr(line.rfind(',') + 1)));
    }
    const auto& zmp = r.metrics["zmp"];
    EXPECT_EQ(left_out, zmp["frames_unloaded"].get<int>());
    EXPECT_EQ(shown, zmp["frames_defined"].get<int>());
    if (shown == 0) {
        EXPECT_TRUE(zmp["min_margin_m"].is_null());
        EXPECT_TRUE(zmp["median_margin_m"].is_null());
    } else {
        // tracking.csv prints 6 significant digits.
        EXPECT_NEAR(lowest, zmp["min_margin_m"].get<double>(), 1e-5 * (1 + std::abs(lowest)));
        EXPECT_GE(zmp["median_margin_m"].get<double>(), zmp["min_margin_m"].get<double>());
    }
    if (left_out > 0) {
        EXPECT_NE(test::slurp((r.dir / "report.md").string())
                      .find("; " + std::to_string(left_out) + " frames left out (no ZMP, no margin)"),
                  std::string::npos);
    }
}

void expect_files_and_no_nan(const TakeRun& r, const RobotSetup& setup) {
    for (const char* f : {"motion.csv", "motion.json", "targets.csv", "metrics.json", "report.md"})
        EXPECT_TRUE(fs::exists(r.dir / f)) << f;
    EXPECT_EQ(int(r.motion.frame_count()), r.summary.frames);
    EXPECT_EQ(r.motion.joint_names.size(), std::size_t(setup.model.num_joints()));
    EXPECT_TRUE(r.motion.q.allFinite());
    for (const char* f : {"motion.csv", "targets.csv", "metrics.json", "report.md"}) {
        const std::string text = test::slurp((r.dir / f).string());
        EXPECT_EQ(text.find("nan"), std::string::npos) << f;
        EXPECT_EQ(text.find("inf"), std::string::npos) << f;
    }
    EXPECT_EQ(r.metrics["violations"]["joint_position"], 0);
    EXPECT_EQ(r.metrics["violations"]["joint_velocity"], 0);
    EXPECT_EQ(r.metrics["ik"]["non_finite_frames"], 0);
    expect_zmp_only_where_defined(r);
}

double rms(const TakeRun& r, const char* key) {
    const auto& v = r.metrics["rms"][key];
    return v.is_object() ? v["total"].get<double>() : v.get<double>();
}

double reachable_rms(const TakeRun& r, const char* wrist) {
    return r.metrics["rms"][wrist]["reachable"]["total"].get<double>();
}

// Values measured on 2026-12-15 with the FrameSolver of docs/retarget.md (predictive warm start,
// level-wise stall rule, light damping, 0.05 rad trust region, angle-error directions, the CoM
// level yielding arm joints on their bounds; "Quality today" there); the
// bounds leave a margin above them. Where the target (table 4.1 or half of table 3.3) is
// met the bound is the target itself.

TEST(RetargetTake, Cmu0205OnHrp2) {
    MIMIC_REQUIRE_FILE(take, test::data_file("mocap/cmu_02_05.c3d"));
    const TakeRun r = run(take, hrp2(), "cmu_hrp2");
    expect_files_and_no_nan(r, hrp2());
    EXPECT_EQ(r.summary.frames, 1854);
    EXPECT_EQ(r.metrics["frames"], 1854);
    EXPECT_DOUBLE_EQ(r.metrics["rate_hz"].get<double>(), 120.0);
    EXPECT_LE(rms(r, "com_xy_m"), 1e-3);            // measured 0.36 mm (0.02 before the CoM level yielded arm joints)
    // A fast take (right hand 1.2 m/s median, 2.8 m/s peak; the thesis's limit was 1 m/s).
    // Measured 3.4 mm (target 1): the CoM level leaves arm joints on their velocity bound to the
    // wrists (FrameSolverOptions::com_yields_arm_bounds), and where the arms swing at full speed
    // HRP-2's trunk (4-5 rad/s) corrects the CoM they move a few frames late; 0.10 mm without it.
    // The fast take is path dependent: the clamping decisions at the velocity bounds split the
    // trajectory (targets perturbed by 1e-15 move these by several mm, docs/ik-solver.md), so the
    // bounds below cover the values measured over the session's builds, not one run's digits.
    // Head 2.9-4.0 mm.
    EXPECT_LE(rms(r, "head_position_m"), 5e-3);
    // Reachable: the arm alone gets there, joints in range (ArmReachCheck). Measured 10.1-18.4 /
    // 25.8-26.5 mm (target 10); 63 / 45 mm without com_yields_arm_bounds (arm joints frozen by the
    // CoM level).
    EXPECT_LE(reachable_rms(r, "left_wrist_position_m"), 0.03);
    EXPECT_LE(reachable_rms(r, "right_wrist_position_m"), 0.035);
    // The stall rule: about 1.5 iterations per frame (9.4 with "error < 1e-6 or 20 iterations").
    EXPECT_LE(r.metrics["ik"]["iterations_mean"].get<double>(), 2.5);  // measured 1.54
    EXPECT_LE(r.metrics["ik"]["frames_at_iteration_cap"].get<int>(), 5);  // measured 1
    EXPECT_GT(r.metrics["rms"]["right_wrist_position_m"]["unreachable"]["frames"].get<int>(), 0);
    // Every frame has a ZMP or is counted as unloaded (vertical ground force under a tenth of the
    // weight, where the ZMP would lie metres away): measured 1721 + 133.
    const int defined = r.metrics["zmp"]["frames_defined"].get<int>(), unloaded = r.metrics["zmp"]["frames_unloaded"].get<int>();
    EXPECT_EQ(defined + unloaded, 1854);
    EXPECT_GT(unloaded, 0);
    // The worst loaded frames are metres outside (measured -5.6 m, at 10-20 % of the weight; the
    // joints chatter at their velocity limits), the typical one is not: median measured 37 mm.
    const double median = r.metrics["zmp"]["median_margin_m"].get<double>();
    EXPECT_GT(median, -0.05);
    EXPECT_LT(median, 0.1);
}

// A standing (static) trial: the slowest take, where the feet-fixed method should track closely.
TEST(RetargetTake, PigStaticTrialOnHrp2) {
    MIMIC_REQUIRE_FILE(take, test::data_file("mocap/pig_static_trial.c3d"));
    const TakeRun r = run(take, hrp2(), "static_hrp2");
    expect_files_and_no_nan(r, hrp2());
    EXPECT_EQ(r.summary.frames, 498);
    EXPECT_LE(rms(r, "com_xy_m"), 1e-3);         // measured 0.00002 mm
    EXPECT_LE(rms(r, "head_position_m"), 1e-3);  // measured 0.0001 mm
    const double left = reachable_rms(r, "left_wrist_position_m"), right = reachable_rms(r, "right_wrist_position_m");
    EXPECT_LE(left, 10e-3);   // measured 0.001 mm
    EXPECT_LE(right, 10e-3);  // measured 0.001 mm
    EXPECT_LE(std::abs(left - right), 2e-3);  // the two wrists alike
    EXPECT_EQ(r.metrics["rms"]["left_wrist_position_m"]["unreachable"]["frames"], 0);
    EXPECT_LE(r.metrics["rms"]["chest_orientation_deg"]["total"].get<double>(), 2.0);  // measured 0.0001 deg
    EXPECT_LE(r.metrics["rms"]["waist_orientation_deg"]["total"].get<double>(), 2.0);  // measured 0.0003 deg
    // Measured 0.76 deg (target 2; 45 before the consistent first pose: the CoM and head held
    // where half-sitting had them took HEAD1's pitch, 19 deg down).
    EXPECT_LE(r.metrics["rms"]["head_orientation_deg"]["total"].get<double>(), 2.0);
    // Every frame inside (the target): each frame converges to its fixed point in one iteration,
    // so the motion no longer chatters at the velocity bound (0.16 with the old stopping rule).
    EXPECT_EQ(r.metrics["zmp"]["inside_support_fraction"].get<double>(), 1.0);
    EXPECT_EQ(r.metrics["zmp"]["frames_defined"], 498);
    EXPECT_EQ(r.metrics["zmp"]["frames_unloaded"], 0);
    EXPECT_LE(r.metrics["ik"]["iterations_mean"].get<double>(), 1.2);  // measured 1.00
    // Table 3.3 halved: arm normals <= 0.05, chest <= 0.055, head <= 0.14.
    EXPECT_LE(rms(r, "left_arm_normal"), 0.05);   // measured 0.009
    EXPECT_LE(rms(r, "right_arm_normal"), 0.05);  // measured 0.011
    EXPECT_LE(rms(r, "chest_normal"), 0.055);     // measured 0.002
    EXPECT_LE(rms(r, "head_normal"), 0.14);  // measured 0.013 (0.77 before)
}

TEST(RetargetTake, OpenSimWalkOnHrp2) {
    MIMIC_REQUIRE_FILE(take, test::data_file("mocap/opensim_subject01_walk1.trc"));
    const TakeRun r = run(take, hrp2(), "walk_hrp2");
    expect_files_and_no_nan(r, hrp2());
    EXPECT_EQ(r.summary.frames, 151);
    EXPECT_DOUBLE_EQ(r.summary.rate_hz, 60.0);
    // Walking with the feet fixed: the CoM still tracks its target, the rest cannot follow a
    // performer who walks away from where the robot's feet stay.
    EXPECT_LE(rms(r, "com_xy_m"), 1e-3);  // measured 0.001 mm
    EXPECT_GT(rms(r, "right_wrist_position_m"), 0.1);
}

TEST(RetargetTake, Cmu0205OnG1) {
    MIMIC_REQUIRE_FILE(take, test::data_file("mocap/cmu_02_05.c3d"));
    if (!g1()) GTEST_SKIP() << "G1 URDF missing";
    const TakeRun r = run(take, *g1(), "cmu_g1");
    expect_files_and_no_nan(r, *g1());
    EXPECT_EQ(r.summary.frames, 1854);
    EXPECT_LE(rms(r, "com_xy_m"), 1e-3);           // measured 0.08 mm (1.15 before)
    // Measured 0.31-1.02 mm over the builds of sessions 4-5 (target 1; 2.1 with the cross-product
    // directions): path dependent like the wrists below (a fast take, the feet-fixed check says so).
    EXPECT_LE(rms(r, "head_position_m"), 1.5e-3);
    // Path dependent like hrp2's run above: the values span the session's builds. Measured 6.2-13.7
    // / 6.7-20.1 mm on the frames the arm alone reaches (target 10); 35 / 37 mm with the
    // cross-product directions and the CoM level freezing arm joints on their bounds.
    const double left = reachable_rms(r, "left_wrist_position_m"), right = reachable_rms(r, "right_wrist_position_m");
    EXPECT_LE(left, 25e-3);
    EXPECT_LE(right, 25e-3);
    EXPECT_LE(std::abs(left - right), 10e-3);  // alike: 0.5-6.4 mm apart (target 2)
    // The trunk no longer turns half round: chest 24.5-47.1 deg (target 2; 90-167 with the
    // cross-product error V_t x V, which drives a direction pulled past 90 degrees to the
    // antipode), head 44.8-70.9 (72).
    EXPECT_LE(r.metrics["rms"]["chest_orientation_deg"]["total"].get<double>(), 60.0);
    EXPECT_LE(r.metrics["rms"]["head_orientation_deg"]["total"].get<double>(), 85.0);
}

TEST(RetargetTake, PigStaticTrialOnG1) {
    MIMIC_REQUIRE_FILE(take, test::data_file("mocap/pig_static_trial.c3d"));
    if (!g1()) GTEST_SKIP() << "G1 URDF missing";
    const TakeRun r = run(take, *g1(), "static_g1");
    expect_files_and_no_nan(r, *g1());
    EXPECT_LE(rms(r, "com_xy_m"), 1e-3);                          // measured 0.00001 mm
    EXPECT_LE(rms(r, "head_position_m"), 1e-3);                   // measured 0.0001 mm (13.6 before)
    EXPECT_LE(reachable_rms(r, "left_wrist_position_m"), 10e-3);  // measured 0.001 mm
    EXPECT_LE(reachable_rms(r, "right_wrist_position_m"), 10e-3); // measured 0.001 mm
    EXPECT_LE(r.metrics["rms"]["chest_orientation_deg"]["total"].get<double>(), 2.0);  // measured 0.0
    EXPECT_LE(r.metrics["rms"]["head_orientation_deg"]["total"].get<double>(), 2.0);   // measured 1.5
    EXPECT_LE(r.metrics["rms"]["waist_orientation_deg"]["total"].get<double>(), 2.0);  // measured 0.001 (4.8 before)
    // Every frame inside and defined (238 of 498 defined before: the arms chattered).
    EXPECT_EQ(r.metrics["zmp"]["inside_support_fraction"].get<double>(), 1.0);
    EXPECT_EQ(r.metrics["zmp"]["frames_defined"], 498);
    EXPECT_LE(rms(r, "left_arm_normal"), 0.05);   // measured 0.047
    EXPECT_LE(rms(r, "head_normal"), 0.14);       // measured 0.026
}

// The built-in maps give arm_normal in the HN convention (eq. 3.1: an elbow bending forward has
// its arm-plane normal to the right, -y of the link at the starting posture): no reversal note.
TEST(RetargetTake, BuiltInMapsAgreeWithTheArmNormalConvention) {
    auto reversed = [](const RobotSetup& s) {
        int n = 0;
        for (const auto& note : s.notes) n += note.find("arm_normal") != std::string::npos;
        return n;
    };
    EXPECT_EQ(reversed(hrp2()), 0);
    if (g1()) {
        EXPECT_EQ(reversed(*g1()), 0);
    }
    const std::string h1 = test::data_file("robots/unitree_h1/h1_description/urdf/h1.urdf");
    if (!h1.empty()) {
        EXPECT_EQ(reversed(load_robot_setup(h1, test::source_dir() + "/samples/robots/h1.map.json", "")), 0);
    }
}

TEST(RetargetTake, NoArmMarkersIsRefusedNamingThem) {
    MIMIC_REQUIRE_FILE(take, test::data_file("mocap/opensim_blanks_for_missing.trc"));
    const fs::path dir = test::temp_dir("retarget_blanks");
    try {
        retarget_take(take, hrp2(), feet_fixed_options(), dir);
        FAIL() << "accepted a take without arm markers";
    } catch (const FormatError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.find(take + ": "), 0u) << what;
        EXPECT_NE(what.find("left_hand, left_arm_normal, left_forearm, right_hand, right_arm_normal"), std::string::npos) << what;
        EXPECT_NE(what.find("left_wrist (no marker like LWRA LWRB)"), std::string::npos) << what;
        EXPECT_NE(what.find("shoulder_right (no marker like RSHO)"), std::string::npos) << what;
    }
    EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace

namespace {

// Markers synthesized on one of Debian's CMU BVH takes (cmu41 placement, no noise, as in the demo),
// written as a TRC; sanitized builds keep the first `sanitized_frames` frames.
std::string synthesized_trc(const std::string& bvh, std::size_t sanitized_frames) {
    SkeletonTake take = read_skeleton(bvh);
    drop_tpose_frame(take);
#if defined(__SANITIZE_ADDRESS__)
    if (take.frame_count() > sanitized_frames) take = skeleton_frames(take, 0, sanitized_frames);
#else
    (void)sanitized_frames;
#endif
    const std::string path = test::temp_dir("retarget_synth") + "/" + fs::path(bvh).stem().string() + ".trc";
    write_trc(hn::synthesize_markers(take, hn::map_skeleton(take), hn::find_marker_placement("cmu41")), path);
    return path;
}

const nlohmann::json& feet_fixed(const TakeRun& r) { return r.metrics["feet_fixed"]; }

bool has_reason(const TakeRun& r, const std::string& words) {
    for (const auto& reason : feet_fixed(r)["reasons"])
        if (reason.get<std::string>().find(words) != std::string::npos) return true;
    return false;
}

}  // namespace

// Issue 5: "say which takes are too fast for feet-fixed kinematics and why", here for every take
// by the run itself (src/eval/feet_fixed_check.hpp). The standing trial suits it on both robots.
TEST(RetargetTake, StandingTrialSuitsFeetFixedOnBothRobots) {
    MIMIC_REQUIRE_FILE(take, test::data_file("mocap/pig_static_trial.c3d"));
    std::vector<double> hand_median;
    for (const RobotSetup* setup : {&hrp2(), g1()}) {
        if (!setup) continue;
        const TakeRun r = run(take, *setup, "static_ff");
        hand_median.push_back(feet_fixed(r)["hand_speed_median_mps"].get<double>());
        EXPECT_TRUE(feet_fixed(r)["suitable"].get<bool>()) << feet_fixed(r).dump();
        EXPECT_LT(feet_fixed(r)["left_foot_travel_m"].get<double>(), 0.005);  // measured 0.6 mm (hrp2), 0.5 (G1)
        EXPECT_LT(feet_fixed(r)["hand_speed_peak_mps"].get<double>(), 0.1);   // measured 0.017 m/s
        EXPECT_EQ(r.metrics["violations"]["frames_at_velocity_limit"], 0);
    }
    // Hand speeds are the performer's (the HN divided by the scale): the same on both robots.
    if (hand_median.size() == 2) {
        EXPECT_NEAR(hand_median[0], hand_median[1], 1e-9);  // 0.0089 m/s
    }
}

// cmu_02_05 is too fast (the performer's hand at 1.3 m/s median; thesis section 4.5.5's limit is
// 1 m/s) and HRP-2's joints sit on their velocity limits for most of it; the OpenSim walk travels.
TEST(RetargetTake, FastAndWalkingTakesSayWhyTheyAreNotFeetFixed) {
    MIMIC_REQUIRE_FILE(fast, test::data_file("mocap/cmu_02_05.c3d"));
    MIMIC_REQUIRE_FILE(walk, test::data_file("mocap/opensim_subject01_walk1.trc"));
    const TakeRun f = run(fast, hrp2(), "fast_ff");
    EXPECT_FALSE(feet_fixed(f)["suitable"].get<bool>());
    EXPECT_TRUE(has_reason(f, "hands move faster than 1.0 m/s")) << feet_fixed(f).dump();
    EXPECT_TRUE(has_reason(f, "velocity limit")) << feet_fixed(f).dump();
    EXPECT_FALSE(has_reason(f, "feet travel")) << feet_fixed(f).dump();
    EXPECT_NEAR(feet_fixed(f)["hand_speed_median_mps"].get<double>(), 1.32, 0.02);  // measured 1.32 (peak 3.20)
    const TakeRun w = run(walk, hrp2(), "walk_ff");
    EXPECT_TRUE(has_reason(w, "feet travel")) << feet_fixed(w).dump();
    const double walked = std::max(feet_fixed(w)["left_foot_travel_m"].get<double>(), feet_fixed(w)["right_foot_travel_m"].get<double>());
    EXPECT_NEAR(walked, 0.67, 0.02);  // measured 0.67 m
}

// The demo's input: markers synthesized on Debian's CMU BVH takes, on hrp2 and G1. All three
// performers travel (01_01 jumps about 3.7 m forward at hrp2's scale, 01_03 and Boxing_Toes step
// about), so none is a feet-fixed take: the run still writes a whole, finite motion that keeps
// every joint limit, and says why.
TEST(RetargetTake, SynthesizedDebianTakesOnBothRobotsSayTheyTravel) {
#if defined(__SANITIZE_ADDRESS__)
    // Sanitized builds (about 10x slower): the demo's take, its first 200 frames.
    const std::vector<const char*> takes = {"01_01.bvh"};
#else
    const std::vector<const char*> takes = {"01_01.bvh", "01_03.bvh", "Boxing_Toes.bvh"};
#endif
    for (const char* name : takes) {
        MIMIC_REQUIRE_FILE(bvh, test::debian_bvh(name));
        const std::string trc = synthesized_trc(bvh, 200);
        double travel[2] = {0.0, 0.0};  // left foot, hrp2 and G1
        for (const RobotSetup* setup : {&hrp2(), g1()}) {
            if (!setup) continue;
            const TakeRun r = run(trc, *setup, "synth");
            SCOPED_TRACE(std::string(name) + " on " + setup->model.name);
            expect_files_and_no_nan(r, *setup);
            travel[setup == g1()] = feet_fixed(r)["left_foot_travel_m"].get<double>();
#if !defined(__SANITIZE_ADDRESS__)
            EXPECT_TRUE(has_reason(r, "feet travel")) << feet_fixed(r).dump();
            // Measured (left foot, hrp2 / G1): 01_01 3.688 / 3.163 m, 01_03 2.261 / 1.939,
            // Boxing_Toes 0.790 / 0.678; faster hand over 1 m/s on 32%, 34%, 47% of the frames
            // (Boxing's punches peak at 7.0 m/s). HRP-2's joints sit on their velocity limit on
            // 98-99% of the frames, G1's (faster joints) on 35-38%.
            EXPECT_GT(travel[setup == g1()], 0.6);
            EXPECT_GT(feet_fixed(r)["fast_hand_fraction"].get<double>(), 0.3);
#endif
        }
        // The check reads the HN model scaled to each robot's height: the same take travels in
        // the ratio of the two heights.
        if (g1()) {
            EXPECT_NEAR(travel[0] / travel[1], hrp2().map.height / g1()->map.height, 1e-9);
        }
    }
}
