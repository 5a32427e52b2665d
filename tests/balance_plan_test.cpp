// The whole-take balance plan (src/balance/balance_plan.hpp): the feet-fixed planner on built
// stances and on a real take through the pipeline, where the IK reads its feet and CoM.
#include <gtest/gtest.h>

#include <filesystem>

#include "src/balance/balance_plan.hpp"
#include "formats/capture_file.hpp"
#include "src/robot/center_of_mass.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/pipeline/retarget_take.hpp"
#include "src/retarget/robot_setup.hpp"
#include "tests/test_support.hpp"

namespace {

using namespace mimic;
using namespace mimic::balance;

hn::HnFrame frame(double left_z, double head_y) {
    hn::HnFrame f;
    f[hn::HnElement::left_foot] = {0.0, 0.1, 0.08 + left_z};
    f[hn::HnElement::right_foot] = {0.0, -0.1, 0.08};
    f[hn::HnElement::head_position] = {0.0, head_y, 1.6};
    for (hn::HnElement e : {hn::HnElement::left_foot, hn::HnElement::right_foot, hn::HnElement::head_position}) f.set_valid(e, true);
    return f;
}

RobotFeetStart unit_feet() {
    RobotFeetStart s;
    s.left_foot.p = {0.0, 0.1, 0.1};
    s.right_foot.p = {0.0, -0.1, 0.1};
    for (SoleShape* sole : {&s.left_sole, &s.right_sole}) {
        // A 0.2 x 0.1 m sole 0.1 m below the foot link's origin.
        sole->corners = {Eigen::Vector3d(-0.1, -0.05, -0.1), Eigen::Vector3d(-0.1, 0.05, -0.1),
                         Eigen::Vector3d(0.1, -0.05, -0.1), Eigen::Vector3d(0.1, 0.05, -0.1)};
        sole->center = {0.0, 0.0, -0.1};
    }
    s.com = {0.01, 0.0};
    return s;
}

TEST(BalancePlan, FeetFixedHoldsTheFeetAndPlansTheAnticipatedCom) {
    std::vector<hn::HnFrame> hn;
    for (int i = 0; i < 50; ++i) hn.push_back(frame(0.0, 0.001 * i));  // the head drifts left, 10 cm/s
    for (int i = 0; i < 50; ++i) hn.push_back(frame(0.06, 0.05));      // then the left foot lifts
    FeetFixedOptions o;
    o.com.max_speed_mps = 0;
    const BalancePlan plan = plan_feet_fixed(hn, 0.01, unit_feet(), o);
    EXPECT_EQ(plan.mode, "feet-fixed");
    ASSERT_EQ(plan.frames.size(), 100u);
    // Both soles down: a 0.2 x 0.3 m rectangle (hull of the two soles).
    const PlanFrame& f0 = plan.frames[0];
    ASSERT_EQ(f0.support.size(), 4u);
    double area = 0;
    for (std::size_t k = 0; k < 4; ++k) {
        const Eigen::Vector2d& a = f0.support[k];
        const Eigen::Vector2d& b = f0.support[(k + 1) % 4];
        area += 0.5 * (a.x() * b.y() - a.y() * b.x());
    }
    EXPECT_NEAR(area, 0.2 * 0.3, 1e-12);
    // Double support: eq. 4.15, alpha of the head's sideways displacement (49 mm over 49 frames).
    EXPECT_NEAR(plan.frames[49].com.y(), 0.12 * 0.049, 1e-12);
    EXPECT_NEAR(plan.frames[49].com.x(), 0.01, 1e-12);
    EXPECT_EQ(plan.frames[49].stance, Stance::double_support);
    // The left foot lifted: single support on the right, the CoM over the right sole's centre.
    EXPECT_EQ(plan.frames[99].stance, Stance::right_support);
    EXPECT_NEAR(plan.frames[99].com.x(), 0.0, 1e-12);
    EXPECT_NEAR(plan.frames[99].com.y(), -0.1, 1e-12);
    for (const PlanFrame& f : plan.frames) {
        EXPECT_TRUE(f.left_contact && f.right_contact);  // the robot's feet never leave the floor
        EXPECT_EQ(f.left_foot.p, Eigen::Vector3d(0.0, 0.1, 0.1));
        EXPECT_EQ(f.right_foot.p, Eigen::Vector3d(0.0, -0.1, 0.1));
        EXPECT_EQ(f.zmp_reference, f.com);
    }
}

TEST(BalancePlan, TheIkHoldsThePlannedFeetOnARealTake) {
    const std::string take = test::data_file("mocap/pig_static_trial.c3d");
    if (!std::filesystem::exists(take)) GTEST_SKIP() << "shared data missing: " << take;
    const retarget::RobotSetup setup = retarget::load_robot_setup("hrp2", "", "");
    const pipeline::RetargetRun run = pipeline::run_retarget(take, setup, {});
    const retarget::SolvedTake& s = run.solved;
    ASSERT_EQ(s.frames(), int(run.human.hn.size()));
    ASSERT_EQ(s.plan.frames.size(), run.human.hn.size());
    EXPECT_EQ(s.plan.mode, "feet-fixed");
    double slide = 0, com = 0;
    for (int i = 0; i < s.frames(); ++i) {
        const balance::PlanFrame& p = s.plan.frames[std::size_t(i)];
        slide = std::max({slide, (s.achieved[std::size_t(i)].left_foot.p - p.left_foot.p).norm(),
                          (s.achieved[std::size_t(i)].right_foot.p - p.right_foot.p).norm()});
        com = std::max(com, (s.achieved[std::size_t(i)].com - p.com).norm());
        EXPECT_EQ(s.targets[std::size_t(i)].com, p.com);
    }
    // The feet are the stack's first level: held to the solver's tolerance; the CoM, the second,
    // within a millimetre on a standing trial.
    EXPECT_LT(slide, 1e-5);
    EXPECT_LT(com, 1e-3);
    // The evaluation measured the ZMP against the plan's polygon on every loaded frame.
    ASSERT_EQ(s.zmp_margin.size(), std::size_t(s.frames()));
    EXPECT_EQ(run.metrics.zmp_frames + run.metrics.zmp_unloaded_frames, s.frames());
}

}  // namespace

namespace {

// A standing trial planned for stepping: no step, the feet on the robot's starting soles.
TEST(BalancePlan, SteppingOnAStandingTrialKeepsTheStartingFeet) {
    const std::string take = mimic::test::data_file("mocap/pig_static_trial.c3d");
    if (!std::filesystem::exists(take)) GTEST_SKIP() << "shared data missing: " << take;
    const mimic::retarget::RobotSetup setup = mimic::retarget::load_robot_setup("hrp2", "", "");
    mimic::hn::HumanOptions human;
    human.calibration.target_height_m = setup.map.height;
    const mimic::hn::HumanTake h = mimic::hn::build_human_take(mimic::read_marker_file(take), human);
    mimic::robot::RobotData data(setup.model);
    mimic::robot::forward_kinematics(setup.model, data, setup.q_start);
    mimic::robot::center_of_mass(setup.model, data);
    const mimic::balance::RobotFeetStart start = mimic::retarget::feet_start(setup, data);
    const mimic::balance::BalancePlan plan =
        mimic::balance::plan_stepping_take(h.hn, h.markers.rate_hz(), start, {}, {});
    EXPECT_EQ(plan.mode, "stepping");
    EXPECT_EQ(plan.steps, 0);
    ASSERT_EQ(plan.frames.size(), h.hn.size());
    // The feet stay on their first footprints, which are the starting soles up to the performer's
    // fore-aft stagger (the placement keeps it; 2.9 mm here), level and unturned.
    const mimic::balance::PlanFrame& f0 = plan.frames.front();
    EXPECT_LT((f0.left_foot.p - start.left_foot.p).norm(), 0.005);
    EXPECT_LT((f0.right_foot.p - start.right_foot.p).norm(), 0.005);
    EXPECT_NEAR(f0.left_foot.p.z(), start.left_foot.p.z(), 1e-9);
    double moved = 0, turned = 0;
    for (const mimic::balance::PlanFrame& f : plan.frames) {
        EXPECT_TRUE(f.left_contact && f.right_contact);
        moved = std::max({moved, (f.left_foot.p - f0.left_foot.p).norm(), (f.right_foot.p - f0.right_foot.p).norm()});
        turned = std::max({turned, (f.left_foot.R - start.left_foot.R).norm(), (f.right_foot.R - start.right_foot.R).norm()});
    }
    EXPECT_EQ(moved, 0.0);
    EXPECT_LT(turned, 1e-9);
    // The upper body goes with the planned CoM: the shift is the CoM plan minus the performer's.
    const mimic::balance::PlanFrame& last = plan.frames.back();
    EXPECT_NEAR((last.target_shift - (last.com - h.hn.back()[mimic::hn::HnElement::com].head<2>())).norm(), 0.0, 1e-12);
}

}  // namespace
