// Self-collision avoidance in the IK (FrameSolverOptions::avoid_self_collision, issue 15 item 3):
// the distance rows as an inequality with a velocity damper, below the feet, the CoM and the head
// position. On the demo take's real capture, HRP-2's arms go into its chest on most frames without
// it and on none with it; what it costs in tracking is measured in docs/retarget.md.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/pipeline/retarget_take.hpp"
#include "src/retarget/robot_setup.hpp"
#include "tests/test_support.hpp"

namespace mimic::retarget {
namespace {

namespace fs = std::filesystem;
using pipeline::RetargetOptions;
using pipeline::retarget_take;

nlohmann::json retarget_boxing(bool avoid, const std::string& tag) {
    const fs::path dir = fs::path(test::temp_dir("avoidance_" + tag)) / "out";
    fs::create_directories(dir);
    const RobotSetup setup = load_robot_setup("hrp2", "", "");
    RetargetOptions options;
    options.ik.avoid_self_collision = avoid;
    retarget_take(test::data_file("mocap/cmu_02_05.c3d"), setup, options, dir);
    nlohmann::json metrics;
    std::ifstream(dir / "metrics.json") >> metrics;
    return metrics;
}

TEST(SelfCollisionAvoidance, TheBoxersArmsStayOutOfTheChest) {
    MIMIC_REQUIRE_FILE(take, test::data_file("mocap/cmu_02_05.c3d"));
    const nlohmann::json off = retarget_boxing(false, "off");
    const nlohmann::json on = retarget_boxing(true, "on");
    ASSERT_TRUE(off["self_collisions"]["checked"].get<bool>());
    // 1272 of 1854 frames measured without avoidance, the deepest CHEST_LINK1 / RARM_LINK3 90 mm.
    EXPECT_GT(off["self_collisions"]["frames"].get<int>(), 1000);
    EXPECT_EQ(on["self_collisions"]["frames"].get<int>(), 0);
    // The levels above the avoidance keep their figures: CoM 0.34 mm, head 1.84 mm measured.
    EXPECT_LT(on["rms"]["com_xy_m"]["total"].get<double>(), 1e-3);
    EXPECT_LT(on["rms"]["head_position_m"]["total"].get<double>(), 3e-3);
    EXPECT_EQ(on["violations"]["joint_position"].get<int>(), 0);
    EXPECT_EQ(on["violations"]["joint_velocity"].get<int>(), 0);
}

}  // namespace
}  // namespace mimic::retarget
