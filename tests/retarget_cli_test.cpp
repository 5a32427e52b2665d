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
    // The summary states the self-collision count, the same as metrics.json.
    ASSERT_TRUE(m["self_collisions"]["checked"].get<bool>());
    EXPECT_TRUE(m["self_collisions"]["reason"].is_null());
    EXPECT_TRUE(m["self_collisions"]["links_not_checked"].empty());
    const int colliding = m["self_collisions"]["frames"].get<int>();
    EXPECT_NE(text.find("  self-collisions: " + std::to_string(colliding) + " of 498 frames"), std::string::npos) << text;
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

// The G1's <collision> elements of which `keep` is true (a mesh, or any element).
std::string g1_collisions_kept(std::string urdf, bool (*keep)(const std::string& element)) {
    for (std::size_t at = urdf.find("<collision"); at != std::string::npos;) {
        const std::size_t end = urdf.find("</collision>", at) + std::string("</collision>").size();
        if (keep(urdf.substr(at, end - at))) {
            at = urdf.find("<collision", end);
        } else {
            urdf.erase(at, end - at);
            at = urdf.find("<collision", at);
        }
    }
    return urdf;
}

// Copies of the G1 URDF (same file name, so the built-in G1 map applies) in a folder without its
// meshes. With only its mesh collisions left, none can be read: the run says it could not check
// self-collisions, and why, never "0 collisions"; the same without any <collision>. With the meshes
// found except both knees', the rest is checked and the knees are listed as not checked.
TEST(RetargetCli, RobotWithoutUsableCollisionGeometryReportsNotChecked) {
    MIMIC_REQUIRE_FILE(take, mimic::test::data_file("mocap/pig_static_trial.c3d"));
    MIMIC_REQUIRE_FILE(g1, mimic::test::data_file("robots/unitree_g1/g1_29dof_rev_1_0.urdf"));
    const fs::path dir = mimic::test::temp_dir("retarget_cli_no_meshes");
    const fs::path copy = dir / "g1_29dof_rev_1_0.urdf";
    const auto retarget = [&](const std::string& urdf, const std::string& out, nlohmann::json& m, std::string& text) {
        std::ofstream(copy, std::ios::trunc) << urdf;
        ASSERT_EQ(run_command(quoted(cli_path()) + " retarget " + quoted(take) + " --robot " + quoted(copy.string()) +
                                  " -o " + quoted((dir / out).string()),
                              &text),
                  0)
            << text;
        std::ifstream(dir / out / "metrics.json") >> m;
    };
    const std::string original = mimic::test::slurp(g1);
    nlohmann::json m;
    std::string text;

    retarget(g1_collisions_kept(original, [](const std::string& e) { return e.find("<mesh") != std::string::npos; }),
             "meshes_missing", m, text);
    EXPECT_FALSE(m["self_collisions"]["checked"].get<bool>());
    EXPECT_TRUE(m["self_collisions"]["frames"].is_null());
    const std::string reason = m["self_collisions"]["reason"].get<std::string>();
    EXPECT_EQ(reason.rfind("none of the robot's 24 collision elements has a usable shape (", 0), 0u) << reason;
    EXPECT_NE(reason.find("meshes/pelvis_contour_link.STL' not found"), std::string::npos) << reason;
    EXPECT_NE(reason.find("; 23 more like it)"), std::string::npos) << reason;
    EXPECT_NE(text.find("  self-collisions: not checked: none of the robot's 24 collision elements"), std::string::npos)
        << text;

    retarget(g1_collisions_kept(original, [](const std::string&) { return false; }), "no_collision", m, text);
    EXPECT_FALSE(m["self_collisions"]["checked"].get<bool>());
    EXPECT_EQ(m["self_collisions"]["reason"], "the robot's URDF has no <collision> element");
    EXPECT_NE(text.find("  self-collisions: not checked: the robot's URDF has no <collision> element"), std::string::npos)
        << text;

    // Mesh paths made absolute (the G1's own meshes) except both knees', which name a missing file.
    std::string urdf = original;
    const auto replace_all = [&urdf](const std::string& from, const std::string& to) {
        for (std::size_t at = urdf.find(from); at != std::string::npos; at = urdf.find(from, at + to.size()))
            urdf.replace(at, from.size(), to);
    };
    replace_all("meshes/left_knee_link.STL", "no_such_knee.STL");
    replace_all("meshes/right_knee_link.STL", "no_such_knee.STL");
    replace_all("filename=\"meshes/", "filename=\"" + fs::path(g1).parent_path().string() + "/meshes/");
    retarget(urdf, "partial", m, text);
    EXPECT_TRUE(m["self_collisions"]["checked"].get<bool>());
    EXPECT_TRUE(m["self_collisions"]["frames"].is_number());
    EXPECT_EQ(m["self_collisions"]["links_not_checked"], nlohmann::json({"left_knee_link", "right_knee_link"}));
    EXPECT_NE(text.find("links not checked (no collision proxy): left_knee_link, right_knee_link"), std::string::npos)
        << text;
}

TEST(RetargetCli, TakeWithoutArmMarkersExits2AndLeavesNoFolder) {
    MIMIC_REQUIRE_FILE(take, mimic::test::data_file("mocap/opensim_blanks_for_missing.trc"));
    const fs::path parent = mimic::test::temp_dir("retarget_cli_blanks");
    const fs::path out = parent / "out";
    std::string text;
    EXPECT_EQ(run_command(quoted(cli_path()) + " retarget " + quoted(take) + " --robot hrp2 -o " + quoted(out.string()), &text), 2);
    EXPECT_NE(text.find("opensim_blanks_for_missing.trc: "), std::string::npos) << text;
    EXPECT_NE(text.find("cannot be built (head_position, head_forward, chest_normal, left_hand,"), std::string::npos) << text;
    EXPECT_NE(text.find("left_wrist (no marker like LWRA LWRB)"), std::string::npos) << text;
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
