// Issue 16, item 5: a broken robot file is refused. Real URDFs (hrp2, the G1, the H1) load; copies
// of them with one value broken (limits inverted, a zero axis, a negative mass, an impossible
// inertia, a NaN) are refused with the joint or link and the values named; `mimic robot inspect`
// lists every problem; `retarget` and `batch` refuse before writing anything.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "formats/format_error.hpp"
#include "src/robot/robot_model.hpp"
#include "src/robot/urdf_validity.hpp"
#include "tests/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using mimic::test::cli_path;
using mimic::test::quoted;
using mimic::test::run_command;
using mimic::test::slurp;

std::string hrp2_path() { return mimic::test::source_dir() + "/samples/robots/hrp2.urdf"; }

// `text` with the first `from` after `anchor` replaced by `to` (the test fails when absent).
std::string mutate(std::string text, const std::string& anchor, const std::string& from, const std::string& to) {
    const auto at = text.find(anchor);
    const auto where = at == std::string::npos ? at : text.find(from, at);
    EXPECT_NE(where, std::string::npos) << anchor << " / " << from;
    if (where != std::string::npos) text.replace(where, from.size(), to);
    return text;
}

// Writes `text` as `name` in a fresh folder (the G1 keeps its file name, so it keeps its map).
std::string write_copy(const std::string& tag, const std::string& name, const std::string& text) {
    const fs::path dir = mimic::test::temp_dir(tag);
    std::ofstream(dir / name) << text;
    return (dir / name).string();
}

std::string load_error(const std::string& path) {
    try {
        mimic::robot::load_urdf_file(path);
    } catch (const mimic::FormatError& e) {
        return e.what();
    }
    return "(loaded)";
}

const char* const kKnee = "name=\"left_knee_joint\"";
const char* const kKneeLink = "<link name=\"left_knee_link\"";

TEST(UrdfValidity, RealRobotsHaveNoProblem) {
    EXPECT_EQ(mimic::robot::urdf_file_problems(hrp2_path()), std::vector<std::string>{});
    for (const char* robot : {"robots/unitree_g1/g1_29dof_rev_1_0.urdf", "robots/unitree_h1/h1_description/urdf/h1.urdf"}) {
        const std::string path = mimic::test::data_file(robot);
        if (path.empty()) continue;  // the shared data is not part of the repository
        EXPECT_EQ(mimic::robot::urdf_file_problems(path), std::vector<std::string>{}) << path;
    }
}

TEST(UrdfValidity, BrokenCopiesOfTheG1AreRefusedNamingJointAndValues) {
    MIMIC_REQUIRE_FILE(g1, mimic::test::data_file("robots/unitree_g1/g1_29dof_rev_1_0.urdf"));
    const std::string text = slurp(g1);
    const std::string name = "g1_29dof_rev_1_0.urdf";
    struct Case {
        const char* tag;
        std::string text;
        std::string message;  // after "FILE: "
    };
    const std::vector<Case> cases{
        {"inverted", mutate(text, kKnee, "lower=\"-0.087267\" upper=\"2.8798\"", "lower=\"2.8798\" upper=\"-0.087267\""),
         "joint 'left_knee_joint': lower limit 2.8798 is above the upper limit -0.087267"},
        {"zero_axis", mutate(text, kKnee, "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0 0\"/>"),
         "joint 'left_knee_joint': zero <axis> (0 0 0): the joint moves about no direction"},
        {"negative_mass", mutate(text, kKneeLink, "<mass value=\"1.932\"/>", "<mass value=\"-1.932\"/>"),
         "link 'left_knee_link': negative mass -1.932 kg"},
        {"negative_velocity", mutate(text, kKnee, "velocity=\"20\"", "velocity=\"-20\""),
         "joint 'left_knee_joint': negative velocity limit -20"},
        // urdfdom itself refuses a number it cannot read, and says which joint.
        {"nan_origin", mutate(text, kKnee, "xyz=\"-0.078273", "xyz=\"nan"),
         "URDF parse error: Unable to parse component [nan] to a double (while parsing a vector value); Malformed "
         "parent origin element for joint [left_knee_joint]; joint xml is not initialized correctly"},
        {"inf_limit", mutate(text, kKnee, "upper=\"2.8798\"", "upper=\"inf\""),
         "URDF parse error: upper value (inf) is not a valid float; Could not parse limit element for joint "
         "[left_knee_joint]; joint xml is not initialized correctly"},
        // ... but it drops an <inertial> it cannot read and goes on: a massless knee, without mimic's check.
        {"nan_mass", mutate(text, kKneeLink, "<mass value=\"1.932\"/>", "<mass value=\"nan\"/>"),
         "URDF parse error: Inertial: mass [nan] is not a float; Could not parse inertial element for Link "
         "[left_knee_link]"},
    };
    for (const Case& c : cases) {
        const std::string path = write_copy(std::string("urdf_validity_g1_") + c.tag, name, c.text);
        EXPECT_EQ(load_error(path), path + ": " + c.message) << c.tag;
    }
    // Inertias: not positive definite (an off-diagonal larger than the diagonal), and one that
    // no body can have (izz above ixx + iyy).
    const std::string not_pd =
        write_copy("urdf_validity_g1_not_pd", name, mutate(text, kKneeLink, "ixy=\"4.82E-05\"", "ixy=\"0.02\""));
    EXPECT_EQ(load_error(not_pd).rfind(not_pd + ": link 'left_knee_link': inertia not positive definite for mass 1.932 "
                                                "kg: principal moments -",
                                       0),
              0u)
        << load_error(not_pd);
    const std::string triangle =
        write_copy("urdf_validity_g1_triangle", name, mutate(text, kKneeLink, "izz=\"0.0015168\"", "izz=\"0.03\""));
    EXPECT_NE(load_error(triangle).find(": link 'left_knee_link': inertia breaks the triangle inequality ("),
              std::string::npos)
        << load_error(triangle);
    EXPECT_NE(load_error(triangle).find("ixx 0.011329, ixy 4.82e-05, ixz -4.49e-05, iyy 0.011277, iyz -0.0007146, izz 0.03)"),
              std::string::npos)
        << load_error(triangle);
}

// Several problems at once: the loader names the first and counts the rest; robot inspect lists
// them all (it said "zero-width range", exit 0, before); retarget and batch write nothing.
// Joints that do not form a tree are named before urdfdom parses the file (on a cycle it refuses
// the file but leaks what it built, which the sanitizer build's leak check reports).
TEST(UrdfValidity, JointsThatDoNotFormATreeAreRefusedNamed) {
    const std::string hrp2 = slurp(hrp2_path());
    const char* const joint = "name=\"RLEG_JOINT0\"";
    const std::string cycle = write_copy("urdf_cycle", "hrp2_cycle.urdf",
                                         mutate(hrp2, joint, "<parent link=\"WAIST\"/>", "<parent link=\"RLEG_LINK5\"/>"));
    const std::string cycle_error = load_error(cycle);
    EXPECT_NE(cycle_error.find(" form a cycle: a URDF is a tree"), std::string::npos) << cycle_error;
    EXPECT_NE(cycle_error.find("RLEG_JOINT0"), std::string::npos) << cycle_error;
    EXPECT_NE(cycle_error.find("RLEG_JOINT5"), std::string::npos) << cycle_error;
    const std::string twice = write_copy("urdf_two_parents", "hrp2_two_parents.urdf",
                                         mutate(hrp2, "name=\"LLEG_JOINT0\"", "<child link=\"LLEG_LINK0\"/>",
                                                "<child link=\"RLEG_LINK0\"/>"));
    EXPECT_EQ(load_error(twice), twice + ": link 'RLEG_LINK0' is the child of two joints, 'RLEG_JOINT0' and "
                                         "'LLEG_JOINT0': a URDF is a tree");
    const std::string self = write_copy("urdf_self_joint", "hrp2_self.urdf",
                                        mutate(hrp2, joint, "<parent link=\"WAIST\"/>", "<parent link=\"RLEG_LINK0\"/>"));
    EXPECT_EQ(load_error(self), self + ": joint 'RLEG_JOINT0' has link 'RLEG_LINK0' as both its parent and its child");
    // robot inspect says the same, exit 2.
    std::string out;
    EXPECT_EQ(run_command(quoted(cli_path()) + " robot inspect " + quoted(cycle), &out), 2) << out;
    EXPECT_NE(out.find("mimic: error: " + cycle + ": joints "), std::string::npos) << out;
}

TEST(UrdfValidity, EveryProblemListedAndNoCommandWritesOutput) {
    const std::string text = slurp(hrp2_path());
    std::string broken = mutate(text, "name=\"RLEG_JOINT3\"", "lower=\"0.000000\" upper=\"2.617994\"",
                                "lower=\"2.617994\" upper=\"0.000000\"");
    broken = mutate(broken, "name=\"LARM_JOINT1\"", "<axis xyz=\"1 0 0\"/>", "<axis xyz=\"0 0 0\"/>");
    broken = mutate(broken, "<link name=\"RLEG_LINK3\"", "<mass value=\"2.1\"/>", "<mass value=\"-2.1\"/>");
    const std::string path = write_copy("urdf_validity_hrp2_three", "hrp2_broken.urdf", broken);
    const std::vector<std::string> expected{
        "joint 'LARM_JOINT1': zero <axis> (0 0 0): the joint moves about no direction",
        "joint 'RLEG_JOINT3': lower limit 2.617994 is above the upper limit 0",
        "link 'RLEG_LINK3': negative mass -2.1 kg"};
    EXPECT_EQ(mimic::robot::urdf_file_problems(path), expected);
    EXPECT_EQ(load_error(path), path + ": " + expected[0] + " (and 2 more problems: mimic robot inspect lists them)");

    std::string out;
    EXPECT_EQ(run_command(quoted(cli_path()) + " robot inspect " + quoted(path), &out), 2) << out;
    EXPECT_EQ(out, "mimic: error: " + path + ": " + expected[0] + "\nmimic: error: " + path + ": " + expected[1] +
                       "\nmimic: error: " + path + ": " + expected[2] + "\n");

    MIMIC_REQUIRE_FILE(take, mimic::test::data_file("mocap/pig_static_trial.c3d"));
    const fs::path root = mimic::test::temp_dir("urdf_validity_commands");
    const std::string robot = " --robot " + quoted(path) + " --map " +
                              quoted(mimic::test::source_dir() + "/samples/robots/hrp2.map.json");
    EXPECT_EQ(run_command(quoted(cli_path()) + " retarget " + quoted(take) + robot + " -o " + quoted((root / "r").string()), &out), 2)
        << out;
    EXPECT_EQ(out, "mimic: error: " + path + ": " + expected[0] + " (and 2 more problems: mimic robot inspect lists them)\n");
    EXPECT_EQ(run_command(quoted(cli_path()) + " batch " + quoted(take) + robot + " -o " + quoted((root / "b").string()), &out), 2)
        << out;
    EXPECT_NE(out.find(path + ": " + expected[0]), std::string::npos) << out;
    EXPECT_TRUE(fs::is_empty(root)) << "a refused robot leaves no output";
}

// Where the line is drawn: a frame (no <inertial>, or mass 0 with a zero inertia) and a locked
// joint (lower == upper) load; a massless link with a negative moment does not.
TEST(UrdfValidity, FramesAndLockedJointsLoad) {
    const std::string urdf = R"(<robot name="r">
  <link name="base"><inertial><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="arm"><inertial><mass value="1"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial></link>
  <link name="imu"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <link name="sole"/>
  <joint name="locked" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
    <limit lower="0.5" upper="0.5" velocity="1" effort="1"/></joint>
  <joint name="imu_mount" type="fixed"><parent link="base"/><child link="imu"/></joint>
  <joint name="sole_mount" type="fixed"><parent link="arm"/><child link="sole"/></joint>
</robot>)";
    EXPECT_EQ(mimic::robot::urdf_problems(urdf, "frames.urdf"), std::vector<std::string>{});
    EXPECT_NO_THROW(mimic::robot::load_urdf_string(urdf, "frames.urdf"));
    std::string bad = urdf;
    bad.replace(bad.find("<mass value=\"0\"/><inertia ixx=\"0\""), 34, "<mass value=\"0\"/><inertia ixx=\"-1\"");
    const auto problems = mimic::robot::urdf_problems(bad, "frames.urdf");
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_EQ(problems[0].rfind("link 'imu': inertia with a negative principal moment: principal moments -1, 0, 0", 0), 0u)
        << problems[0];
}

}  // namespace
