// `mimic retarget` end to end: a real take gives the output folder and a summary; a take or a map
// that cannot be transferred gives exit status 2, one line naming what is missing, and no folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "tests/test_support.hpp"

namespace {

using mimic::test::cli_path;
using mimic::test::run_command;
namespace fs = std::filesystem;

std::string quoted(const std::string& s) { return "'" + s + "'"; }

TEST(RetargetCli, WritesTheFolderAndPrintsTheSummary) {
    MIMIC_REQUIRE_FILE(take, mimic::test::data_file("mocap/pig_static_trial.c3d"));
    const fs::path out = fs::path(mimic::test::temp_dir("retarget_cli")) / "static";
    std::string text;
    ASSERT_EQ(run_command(quoted(cli_path()) + " retarget " + quoted(take) + " --robot hrp2 -o " + quoted(out.string()), &text), 0)
        << text;
    EXPECT_NE(text.find("498 frames, 4.14 s at 120.0 Hz"), std::string::npos) << text;
    EXPECT_NE(text.find("violations: joint position 0, joint velocity 0"), std::string::npos) << text;
    for (const char* f : {"motion.csv", "motion.json", "targets.csv", "tracking.csv", "metrics.json", "report.md"})
        EXPECT_TRUE(fs::exists(out / f)) << f;
    nlohmann::json m;
    std::ifstream(out / "metrics.json") >> m;
    for (const char* key : {"com_xy_m", "head_position_m", "left_wrist_position_m", "right_wrist_position_m",
                            "head_orientation_deg", "chest_orientation_deg", "waist_orientation_deg", "left_arm_normal",
                            "right_arm_normal", "chest_normal", "head_normal"})
        EXPECT_TRUE(m["rms"].contains(key)) << key;
    EXPECT_TRUE(m["zmp"].contains("inside_support_fraction"));
    EXPECT_TRUE(m["zmp"].contains("min_margin_m"));
    EXPECT_TRUE(m.contains("self_collisions"));
    for (const char* key : {"frames_per_second", "ik_us_per_frame_median", "ik_us_per_frame_p99"})
        EXPECT_TRUE(m["timing"].contains(key)) << key;
    nlohmann::json motion;
    std::ifstream(out / "motion.json") >> motion;
    EXPECT_EQ(motion["joint_names"].size(), 30u);
    EXPECT_EQ(motion["frames"], 498);
    EXPECT_EQ(motion["provenance"]["stack"], "samples/stacks/feet_fixed.json");
    std::ifstream csv(out / "motion.csv");
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(header.rfind("time,base_x,base_y,base_z,base_qw,base_qx,base_qy,base_qz,", 0), 0u) << header;
}

TEST(RetargetCli, TakeWithoutArmMarkersExits2AndLeavesNoFolder) {
    MIMIC_REQUIRE_FILE(take, mimic::test::data_file("mocap/opensim_blanks_for_missing.trc"));
    const fs::path parent = mimic::test::temp_dir("retarget_cli_blanks");
    const fs::path out = parent / "out";
    std::string text;
    EXPECT_EQ(run_command(quoted(cli_path()) + " retarget " + quoted(take) + " --robot hrp2 -o " + quoted(out.string()), &text), 2);
    EXPECT_NE(text.find("opensim_blanks_for_missing.trc: "), std::string::npos) << text;
    EXPECT_NE(text.find("left_hand needs left_wrist"), std::string::npos) << text;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
    EXPECT_TRUE(fs::is_empty(parent)) << "left something in " << parent;
}

TEST(RetargetCli, MapNamingAMissingLinkExits2AndLeavesNoFolder) {
    MIMIC_REQUIRE_FILE(take, mimic::test::data_file("mocap/pig_static_trial.c3d"));
    const fs::path parent = mimic::test::temp_dir("retarget_cli_map");
    const std::string map = (parent / "bad.map.json").string();
    {
        std::ifstream in(mimic::test::source_dir() + "/samples/robots/hrp2.map.json");
        nlohmann::json j;
        in >> j;
        j["left_wrist"]["link"] = "LARM_HAND_GONE";
        j["posture"] = nlohmann::json::object();  // the posture file lives beside the built-in map
        std::ofstream(map) << j.dump();
    }
    const fs::path out = parent / "out";
    std::string text;
    EXPECT_EQ(run_command(quoted(cli_path()) + " retarget " + quoted(take) + " --robot hrp2 --map " + quoted(map) + " -o " +
                              quoted(out.string()),
                          &text),
              2);
    EXPECT_NE(text.find("LARM_HAND_GONE"), std::string::npos) << text;
    EXPECT_NE(text.find("left_wrist.link"), std::string::npos) << text;
    EXPECT_FALSE(fs::exists(out));
}

}  // namespace
