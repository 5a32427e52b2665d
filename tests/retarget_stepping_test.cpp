// Stepping (issue 17; docs/stepping.md) through the whole pipeline: on the shared treadmill walk
// and on markers synthesized from Debian's CMU 01_01 (walks, jumps, turns), `--mode auto` plans
// the steps; the stance feet hold, the planned CoM realises its ZMP reference, nothing is NaN and
// no limit is broken. A standing trial stays feet fixed under auto and stands still when stepping
// is forced. Figures measured on hrp2 (session 11) are in the comments; the bounds leave room.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "formats/marker_writers.hpp"
#include "formats/skeleton_reader.hpp"
#include "src/hn/marker_placement.hpp"
#include "src/hn/skeleton_map.hpp"
#include "src/hn/synthetic_markers.hpp"
#include "src/pipeline/retarget_take.hpp"
#include "tests/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mimic;

const retarget::RobotSetup& hrp2() {
    static const retarget::RobotSetup s = retarget::load_robot_setup("hrp2", "", "");
    return s;
}

std::size_t lines(const fs::path& file) {
    std::ifstream in(file);
    std::size_t n = 0;
    for (std::string line; std::getline(in, line);) ++n;
    return n;
}

void expect_playable(const pipeline::RetargetRun& run) {
    EXPECT_TRUE(run.solved.q.allFinite());
    EXPECT_EQ(run.metrics.non_finite_frames, 0);
    EXPECT_EQ(run.metrics.violations.joint_position, 0);
    EXPECT_EQ(run.metrics.violations.joint_velocity, 0);
}

TEST(RetargetStepping, TreadmillWalkStepsOnHrp2) {
    const std::string take = test::data_file("mocap/opensim_subject01_walk1.trc");
    if (!fs::exists(take)) GTEST_SKIP() << "shared data missing: " << take;
    const pipeline::RetargetRun run = pipeline::run_retarget(take, hrp2(), {});
    EXPECT_EQ(run.mode.mode, pipeline::BalanceMode::stepping) << run.mode.why;
    EXPECT_EQ(run.metrics.stepping.mode, "stepping");
    EXPECT_EQ(run.metrics.stepping.steps, 3);        // hand marks in docs/stepping.md
    EXPECT_EQ(run.metrics.stepping.footprints, 5);
    expect_playable(run);
    // The stance feet (measured: slide 0.76 mm, 0.06 mm into the floor, 0.25 mm above it).
    EXPECT_EQ(run.metrics.feet.stances, 5);
    EXPECT_LT(run.metrics.feet.slide_max_m, 2e-3);
    EXPECT_LT(run.metrics.feet.penetration_max_m, 1e-3);
    EXPECT_LT(run.metrics.feet.stance_float_max_m, 2e-3);
    // The planned CoM's cart-table ZMP follows the reference (measured 1.45 mm RMS).
    EXPECT_LT(run.metrics.zmp_reference_tracking_rms_m, 5e-3);
    // Every frame of the plan has a support polygon, and the feet are where the plan has them.
    for (const balance::PlanFrame& f : run.solved.plan.frames) EXPECT_GE(f.support.size(), 4u);
}

TEST(RetargetStepping, StancesAndFootprintsAreWritten) {
    const std::string take = test::data_file("mocap/opensim_subject01_walk1.trc");
    if (!fs::exists(take)) GTEST_SKIP() << "shared data missing: " << take;
    const fs::path dir = test::temp_dir("retarget_stepping_files");
    const pipeline::RetargetSummary s = pipeline::retarget_take(take, hrp2(), {}, dir);
    EXPECT_EQ(lines(dir / "stances.csv"), std::size_t(s.frames) + 1);  // a header and a row per frame
    EXPECT_EQ(lines(dir / "footprints.csv"), 6u);                      // a header and 5 footprints
    nlohmann::json m;
    std::ifstream(dir / "metrics.json") >> m;
    EXPECT_EQ(m["stepping"]["mode"], "stepping");
    EXPECT_EQ(m["stepping"]["steps"], 3);
    EXPECT_TRUE(m["feet"].contains("landing_speed_max_m_s"));
    EXPECT_TRUE(m["zmp"].contains("reference_tracking_rms_m"));
    nlohmann::json motion;
    std::ifstream(dir / "motion.json") >> motion;
    EXPECT_EQ(motion["provenance"]["mode"], "stepping") << motion.dump().substr(0, 400);
    fs::remove_all(dir);
}

TEST(RetargetStepping, StandingTrialStaysFeetFixedUnderAutoAndStandsWhenStepping) {
    const std::string take = test::data_file("mocap/pig_static_trial.c3d");
    if (!fs::exists(take)) GTEST_SKIP() << "shared data missing: " << take;
    const pipeline::RetargetRun automatic = pipeline::run_retarget(take, hrp2(), {});
    EXPECT_EQ(automatic.mode.mode, pipeline::BalanceMode::feet_fixed) << automatic.mode.why;
    pipeline::RetargetOptions o;
    o.mode = pipeline::BalanceMode::stepping;
    const pipeline::RetargetRun stepping = pipeline::run_retarget(take, hrp2(), o);
    EXPECT_EQ(stepping.metrics.stepping.steps, 0);
    expect_playable(stepping);
    // Standing planned as stepping: as still as feet fixed (measured: every RMS 0.00 mm, the ZMP
    // inside on every frame).
    EXPECT_LT(stepping.metrics.feet.slide_max_m, 1e-4);
    EXPECT_LT(stepping.metrics.com.norm.rms(), 1e-4);
    EXPECT_LT(stepping.metrics.head_position.norm.rms(), 1e-3);
    EXPECT_EQ(stepping.metrics.zmp_inside_fraction(), 1.0);
}

TEST(RetargetStepping, Cmu0101FollowsTheTravellingPerformer) {
    const std::string bvh = test::debian_bvh("01_01.bvh");
    if (!fs::exists(bvh)) GTEST_SKIP() << "Debian's assimp-testmodels missing: " << bvh;
    SkeletonTake skeleton = read_skeleton(bvh);
    drop_tpose_frame(skeleton);
    const std::string trc = test::temp_dir("retarget_stepping_0101") + "/01_01.trc";
    write_trc(hn::synthesize_markers(skeleton, hn::map_skeleton(skeleton), hn::find_marker_placement("cmu41")), trc);
    pipeline::RetargetOptions ff;
    ff.mode = pipeline::BalanceMode::feet_fixed;
    const pipeline::RetargetRun fixed = pipeline::run_retarget(trc, hrp2(), ff);
    const pipeline::RetargetRun run = pipeline::run_retarget(trc, hrp2(), {});
    EXPECT_EQ(run.mode.mode, pipeline::BalanceMode::stepping) << run.mode.why;
    EXPECT_GE(run.metrics.stepping.steps, 15);  // measured 18
    expect_playable(run);
    // The performer crosses 3.7 m: feet fixed leaves the head 1.70 m behind, stepping 0.32 m
    // (the robot's 0.30 m steps and its joints' speeds lag the jumps; docs/stepping.md).
    EXPECT_GT(fixed.metrics.head_position.norm.rms(), 1.0);
    EXPECT_LT(run.metrics.head_position.norm.rms(), 0.5 * fixed.metrics.head_position.norm.rms());
    EXPECT_LT(run.metrics.left_wrist.position.norm.rms(), 0.5 * fixed.metrics.left_wrist.position.norm.rms());
    EXPECT_LT(run.metrics.zmp_reference_tracking_rms_m, 0.01);  // measured 6.6 mm (bridged jumps)
    // The swing foot yields to the stance foot: one 5 m/s swing the legs cannot follow slides the
    // stance foot 30 mm (100 mm with the feet equally weighted; docs/stepping.md).
    EXPECT_LT(run.metrics.feet.slide_max_m, 0.05);
}

}  // namespace

namespace {

// G1 on the treadmill walk (its own map, not shipped with mimic: the URDF from ../shared/data).
TEST(RetargetStepping, TreadmillWalkStepsOnG1) {
    const std::string take = mimic::test::data_file("mocap/opensim_subject01_walk1.trc");
    const std::string urdf = mimic::test::data_file("robots/unitree_g1/g1_29dof_rev_1_0.urdf");
    if (!fs::exists(take) || !fs::exists(urdf)) GTEST_SKIP() << "shared data missing: " << take << " or " << urdf;
    const mimic::retarget::RobotSetup g1 = mimic::retarget::load_robot_setup(urdf, "", "");
    const mimic::pipeline::RetargetRun run = mimic::pipeline::run_retarget(take, g1, {});
    EXPECT_EQ(run.metrics.stepping.mode, "stepping");
    EXPECT_EQ(run.metrics.stepping.steps, 3);
    expect_playable(run);
    // Measured: CoM 0.1 mm from the plan, head 19 mm; soles slide 2.1 mm, sink 0.2 mm, float 0.5 mm;
    // the plan's ZMP 1.1 mm RMS from its reference.
    EXPECT_LT(run.metrics.com.norm.rms(), 1e-3);
    EXPECT_LT(run.metrics.head_position.norm.rms(), 0.04);
    EXPECT_LT(run.metrics.feet.slide_max_m, 5e-3);
    EXPECT_LT(run.metrics.feet.penetration_max_m, 1e-3);
    EXPECT_LT(run.metrics.feet.stance_float_max_m, 2e-3);
    EXPECT_LT(run.metrics.zmp_reference_tracking_rms_m, 5e-3);
}

}  // namespace
