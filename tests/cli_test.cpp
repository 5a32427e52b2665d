// The `mimic` command end to end: inspect and hn on real takes, and the refusal contract
// (exit status 2, a one-line message naming the file, no partial output).
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

using mimic::test::cli_path;
using mimic::test::run_command;

namespace {

std::string quoted(const std::string& s) { return "'" + s + "'"; }

}  // namespace

TEST(CliInspect, C3dJsonListsMarkersAndComputedPointsApart) {
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file("mocap/pig_movement_trial.c3d"));
    std::string out;
    ASSERT_EQ(run_command(quoted(cli_path()) + " inspect --json " + quoted(path) + " 2>/dev/null", &out), 0) << out;
    const auto j = nlohmann::json::parse(out);
    EXPECT_EQ(j["format"], "c3d");
    EXPECT_EQ(j["processor"], "intel");
    EXPECT_EQ(j["frames"], 323);
    EXPECT_DOUBLE_EQ(j["rate_hz"].get<double>(), 120.0);
    EXPECT_EQ(j["markers"].size(), 39u);
    EXPECT_EQ(j["computed_points"].size(), 200u);
    EXPECT_EQ(j["units"], "mm");
}

TEST(CliInspect, SaysWhichSamplesTheFileItselfFilled) {
    // CMU 02_05: the lab's own fills carry a C3D residual of 0 (LFRM: 141 of 1854 frames, 7.6%);
    // its measured samples a residual the file states (LFRM: 9.58 mm on average, as the C3D
    // residual word decodes: low byte x |POINT:SCALE|). The Plug-in Gait trial is processed
    // throughout (residual 0 everywhere: no fill is told apart, and there is no residual column).
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file("mocap/cmu_02_05.c3d"));
    std::string out;
    ASSERT_EQ(run_command(quoted(cli_path()) + " inspect " + quoted(path), &out), 0) << out;
    EXPECT_NE(out.find("  name                    missing   longest gap   impossible  filled in file  mean residual\n"), std::string::npos)
        << out;
    EXPECT_NE(out.find("  LFRM                    0.0%      0 frames      0           7.6%            9.58 mm\n"), std::string::npos) << out;
    EXPECT_NE(out.find("warning    550 samples of 8 markers filled by the file's writer (residual 0)"), std::string::npos) << out;
    ASSERT_EQ(run_command(quoted(cli_path()) + " inspect --json " + quoted(path) + " 2>/dev/null", &out), 0) << out;
    const auto j = nlohmann::json::parse(out);
    EXPECT_EQ(j["markers"][6]["name"], "LFRM");
    EXPECT_EQ(j["markers"][6]["filled_frames"], 141);
    EXPECT_EQ(j["markers"][0]["filled_frames"], 0);
    EXPECT_NEAR(j["markers"][6]["mean_residual_m"].get<double>(), 9.58e-3, 0.005e-3);
    MIMIC_REQUIRE_FILE(pig, mimic::test::data_file("mocap/pig_movement_trial.c3d"));
    ASSERT_EQ(run_command(quoted(cli_path()) + " inspect --json " + quoted(pig) + " 2>/dev/null", &out), 0) << out;
    EXPECT_TRUE(nlohmann::json::parse(out)["markers"][0]["mean_residual_m"].is_null());
}

TEST(CliInspect, SaysHowFarEachMarkerStraysFromItsSegment) {
    // The CMU head cap: its four markers stray 0.9-2.0 mm RMS from the cap's mean shape; the
    // right upper arm's shoulder marker 9.4 mm (it rides the acromion, not the humerus). A static
    // Plug-in Gait trial stays below 1.5 mm everywhere.
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file("mocap/cmu_02_05.c3d"));
    std::string out;
    ASSERT_EQ(run_command(quoted(cli_path()) + " inspect " + quoted(path), &out), 0) << out;
    EXPECT_NE(out.find("segments   marker set cmu41 (chosen from the labels)"), std::string::npos) << out;
    EXPECT_NE(out.find("  head                1820 frames   LFHD 1.17 (0.51)  RFHD 0.91 (0.35)  LBHD 1.70 (0.75)  RBHD 2.00 (0.85)\n"),
              std::string::npos)
        << out;
    ASSERT_EQ(run_command(quoted(cli_path()) + " inspect --json --markerset cmu41 " + quoted(path) + " 2>/dev/null", &out), 0)
        << out;
    const auto j = nlohmann::json::parse(out)["segments"];
    EXPECT_EQ(j["marker_set"], "cmu41");
    EXPECT_EQ(j["note"], "as asked");
    ASSERT_EQ(j["groups"].size(), 13u);  // the 15 segments but the two thighs (two markers each)
    bool seen = false;
    for (const auto& g : j["groups"])
        if (g["name"] == "right_upper_arm") {
            seen = true;
            EXPECT_EQ(g["markers"][0]["name"], "RSHO");
            EXPECT_NEAR(g["markers"][0]["off_rigid_m"].get<double>(), 9.40e-3, 0.01e-3);
        }
    EXPECT_TRUE(seen);

    MIMIC_REQUIRE_FILE(still, mimic::test::data_file("mocap/pig_static_trial.c3d"));
    ASSERT_EQ(run_command(quoted(cli_path()) + " inspect --json " + quoted(still) + " 2>/dev/null", &out), 0) << out;
    const auto s = nlohmann::json::parse(out)["segments"];
    EXPECT_EQ(s["marker_set"], "plug_in_gait");
    ASSERT_EQ(s["groups"].size(), 13u);  // its thighs have two markers too
    for (const auto& g : s["groups"])
        for (const auto& m : g["markers"]) EXPECT_LT(m["off_rigid_m"].get<double>(), 1.5e-3) << g["name"] << " " << m["name"];

    // No marker set with segments: said, not fatal.
    MIMIC_REQUIRE_FILE(opensim, mimic::test::data_file("mocap/opensim_subject01_walk1.trc"));
    ASSERT_EQ(run_command(quoted(cli_path()) + " inspect " + quoted(opensim), &out), 0) << out;
    EXPECT_NE(out.find("segments   marker set opensim_tutorial defines no segments\n"), std::string::npos) << out;
    MIMIC_REQUIRE_FILE(blanks, mimic::test::data_file("mocap/opensim_blanks_for_missing.trc"));
    ASSERT_EQ(run_command(quoted(cli_path()) + " inspect --json --markerset cmu41 " + quoted(blanks) + " 2>/dev/null", &out), 0)
        << out;
    const auto none = nlohmann::json::parse(out)["segments"];
    EXPECT_EQ(none["note"], "no segment of cmu41 has three markers measured together");
    EXPECT_TRUE(none["groups"].empty());
    EXPECT_NE(run_command(quoted(cli_path()) + " inspect --markerset no_such_set " + quoted(path), &out), 0);
    EXPECT_NE(out.find("no_such_set"), std::string::npos) << out;
}

TEST(CliInspect, TextForABvhTakeShowsTheJointTree) {
    MIMIC_REQUIRE_FILE(path, mimic::test::debian_bvh("01_01.bvh"));
    std::string out;
    ASSERT_EQ(run_command(quoted(cli_path()) + " inspect " + quoted(path), &out), 0) << out;
    EXPECT_NE(out.find("frames     2752 (first frame is a T-pose)"), std::string::npos) << out;
    EXPECT_NE(out.find("rate       120 Hz"), std::string::npos) << out;
    EXPECT_NE(out.find("LeftUpLeg"), std::string::npos) << out;
}

TEST(CliRefusal, BadFilesExitWithStatusTwoAndOneLine) {
    const std::string dir = mimic::test::temp_dir("cli");
    const std::string empty = dir + "/empty.c3d", garbage = dir + "/garbage.trc";
    std::ofstream(empty).close();
    std::ofstream(garbage) << "PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\n";
    for (const std::string& f : {empty, garbage, dir + "/missing.c3d", dir}) {
        std::string out;
        EXPECT_EQ(run_command(quoted(cli_path()) + " inspect " + quoted(f), &out), 2) << out;
        ASSERT_FALSE(out.empty());
        EXPECT_EQ(out.find("mimic: error: "), 0u) << out;
        EXPECT_NE(out.find(std::filesystem::path(f).filename().string()), std::string::npos) << out;
        EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
    }
    std::filesystem::remove_all(dir);
}

TEST(CliHn, WritesCsvAndRefusesATakeWithoutArmsLeavingNoFile) {
    MIMIC_REQUIRE_FILE(good, mimic::test::data_file("mocap/cmu_02_05.c3d"));
    MIMIC_REQUIRE_FILE(bad, mimic::test::data_file("mocap/opensim_blanks_for_missing.trc"));
    const std::string dir = mimic::test::temp_dir("cli-hn");
    std::string out;
    ASSERT_EQ(run_command(quoted(cli_path()) + " hn " + quoted(good) + " --height 1.539 -o " + quoted(dir + "/hn.csv"), &out), 0)
        << out;
    std::ifstream csv(dir + "/hn.csv");
    std::size_t lines = 0;
    for (std::string line; std::getline(csv, line);) ++lines;
    EXPECT_EQ(lines, 1855u);  // header + 1854 frames

    EXPECT_EQ(run_command(quoted(cli_path()) + " hn " + quoted(bad) + " -o " + quoted(dir + "/bad.csv"), &out), 2);
    EXPECT_NE(out.find("left_arm_normal"), std::string::npos) << out;
    EXPECT_FALSE(std::filesystem::exists(dir + "/bad.csv"));
    for (const auto& e : std::filesystem::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
    std::filesystem::remove_all(dir);
}

// An FBX skeleton that is not a humanoid (assimp's test model: two bone chains of an armature).
// The FBX reader takes it (skeleton_reader_test), but no HN model can be built from it: `mimic hn`
// ends with exit 2 and names the joints it could not find, and writes nothing.
TEST(CliHn, RefusesAnFbxSkeletonThatIsNotAHumanoid) {
    MIMIC_REQUIRE_FILE(fbx, std::string("/usr/share/assimp/models/FBX/animation_with_skeleton.fbx"));
    const std::string dir = mimic::test::temp_dir("cli-hn-fbx");
    std::string out;
    EXPECT_EQ(run_command(quoted(cli_path()) + " hn " + quoted(fbx) + " -o " + quoted(dir + "/hn.csv"), &out), 2) << out;
    EXPECT_EQ(out.find("mimic: error: "), 0u) << out;
    EXPECT_NE(out.find("animation_with_skeleton.fbx"), std::string::npos) << out;
    EXPECT_NE(out.find("no joint found for pelvis"), std::string::npos) << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
    EXPECT_FALSE(std::filesystem::exists(dir + "/hn.csv"));
    std::filesystem::remove_all(dir);
}

TEST(CliRobotInspect, BuiltInHrp2AndG1ByItsFileName) {
    std::string out;
    ASSERT_EQ(run_command(quoted(cli_path()) + " robot inspect hrp2 --json 2>/dev/null", &out), 0) << out;
    const auto j = nlohmann::json::parse(out);
    EXPECT_EQ(j["dof"], 30);
    EXPECT_NEAR(j["mass_kg"].get<double>(), 58.0, 1e-9);
    EXPECT_DOUBLE_EQ(j["map"]["height_m"].get<double>(), 1.539);
    EXPECT_EQ(j["map"]["left_wrist"], "LARM_WRIST");
    EXPECT_TRUE(j["suspicious"].empty()) << j["suspicious"].dump();

    MIMIC_REQUIRE_FILE(g1, mimic::test::data_file("robots/unitree_g1/g1_29dof_rev_1_0.urdf"));
    ASSERT_EQ(run_command(quoted(cli_path()) + " robot inspect --json " + quoted(g1) + " 2>/dev/null", &out), 0) << out;
    const auto g = nlohmann::json::parse(out);
    EXPECT_EQ(g["dof"], 29);
    // The file name is the one the built-in g1 map was written for: inspect resolves the robot as
    // retarget does (resolve_robot) and shows that map, not a guess.
    EXPECT_EQ(g["map"]["origin"], "built-in samples/robots/g1.map.json");
    EXPECT_EQ(g["map"]["head"], "head_link");
    EXPECT_EQ(g["map"]["left_foot"], "left_ankle_roll_link");

    EXPECT_EQ(run_command(quoted(cli_path()) + " robot inspect no_such_robot", &out), 2);
    EXPECT_NE(out.find("no_such_robot: not a URDF file nor a built-in robot"), std::string::npos) << out;
}
