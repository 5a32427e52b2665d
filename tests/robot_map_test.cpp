// Robot maps: the built-in maps load against their URDFs, the name-based guess finds the same
// links on Unitree's G1 and H1, and every kind of bad map is refused with its one-line message.
#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <urdf_parser/urdf_parser.h>

#include "formats/format_error.hpp"
#include "src/core/embedded_samples.hpp"
#include "src/robot/robot_map.hpp"
#include "src/robot/robot_map_guess.hpp"
#include "test_support.hpp"

namespace {

using mimic::FormatError;
using mimic::robot::RobotMap;
using mimic::robot::UrdfSummary;

constexpr double kDeg = std::numbers::pi / 180.0;

std::string hrp2_urdf() { return mimic::test::source_dir() + "/samples/robots/hrp2.urdf"; }
std::string g1_urdf() { return mimic::test::data_file("robots/unitree_g1/g1_29dof_rev_1_0.urdf"); }
std::string h1_urdf() {
    return mimic::test::data_file("robots/unitree_h1/h1_description/urdf/h1.urdf");
}

// Parsed with urdfdom here, as a caller with its own model would.
UrdfSummary summary_by_urdfdom(const std::string& path) {
    const auto model = urdf::parseURDFFile(path);
    EXPECT_TRUE(model != nullptr) << path;
    return mimic::robot::summarize_urdf(*model, path);
}

double posture_angle(const RobotMap& map, const std::string& joint) {
    for (const auto& [name, angle] : map.posture) {
        if (name == joint) return angle;
    }
    return std::nan("");
}

// The message of the FormatError `fn` throws, or "" when it throws none.
template <typename Fn>
std::string error_of(Fn fn) {
    try {
        fn();
    } catch (const FormatError& e) {
        return e.what();
    }
    return "";
}

TEST(RobotMap, Hrp2MapLoadsWithItsPostureFile) {
    const UrdfSummary urdf = mimic::robot::read_urdf_summary(hrp2_urdf());
    const RobotMap map = mimic::robot::load_robot_map(mimic::robot::builtin_robot_map_path("hrp2"), urdf);
    EXPECT_EQ(map.robot, "hrp2");
    EXPECT_DOUBLE_EQ(map.height, 1.539);
    EXPECT_EQ(mimic::robot::robot_map_urdf_path(map), hrp2_urdf());
    EXPECT_EQ(map.head.link, "HEAD_CENTER");
    EXPECT_EQ(map.left_foot.sole.frame, "LLEG_SOLE");
    EXPECT_DOUBLE_EQ(map.right_foot.sole.length, 0.24);
    EXPECT_DOUBLE_EQ(map.right_foot.sole.width, 0.136);
    EXPECT_DOUBLE_EQ(map.right_foot.sole.center.x(), 0.015);
    EXPECT_TRUE(map.left_wrist.forearm.isApprox(Eigen::Vector3d(0, 0, -1)));
    EXPECT_DOUBLE_EQ(map.step_limits.max_height, 0.15);
    // The half-sitting file names all 30 joints.
    ASSERT_EQ(map.posture.size(), 30u);
    EXPECT_NE(map.posture_file.find("hrp2.half_sitting.json"), std::string::npos);
    EXPECT_NEAR(posture_angle(map, "RLEG_JOINT2"), -26 * kDeg, 1e-9);
    EXPECT_NEAR(posture_angle(map, "LLEG_JOINT3"), 50 * kDeg, 1e-9);
    EXPECT_NEAR(posture_angle(map, "RARM_JOINT1"), -10 * kDeg, 1e-9);
    EXPECT_NEAR(posture_angle(map, "LARM_JOINT1"), 10 * kDeg, 1e-9);
    EXPECT_NEAR(posture_angle(map, "CHEST_JOINT1"), 2 * kDeg, 1e-9);
}

// The maps and the HRP-2 URDF compiled into the library: what `mimic` uses without a data folder.
TEST(RobotMap, BuiltInMapsNeedNoDataFolder) {
    std::string_view urdf_text;
    ASSERT_TRUE(mimic::embedded_sample("robots/hrp2.urdf", urdf_text));
    const UrdfSummary urdf =
        mimic::robot::parse_urdf_summary(std::string(urdf_text), "samples/robots/hrp2.urdf");
    EXPECT_EQ(urdf.root, "WAIST");
    EXPECT_EQ(urdf.joints.size(), 30u);
    const RobotMap map = mimic::robot::builtin_robot_map("hrp2");
    mimic::robot::check_robot_map(map, urdf);
    EXPECT_EQ(map.file, "samples/robots/hrp2.map.json");
    EXPECT_EQ(map.posture_file, "samples/robots/hrp2.half_sitting.json");
    EXPECT_EQ(map.posture.size(), 30u);
    EXPECT_NEAR(posture_angle(map, "RARM_JOINT3"), -30 * kDeg, 1e-9);
    EXPECT_EQ(mimic::robot::builtin_robot_map("g1").left_wrist.link, "left_wrist_yaw_link");
    EXPECT_EQ(mimic::robot::builtin_robot_map("h1").left_wrist.link, "left_elbow_link");
    EXPECT_EQ(error_of([] { mimic::robot::builtin_robot_map("nao"); }),
              "nao: no built-in robot map of that name (built in: g1, h1, hrp2)");
}

TEST(RobotMap, UnitreeMapsLoadAgainstTheSharedUrdfs) {
    MIMIC_REQUIRE_FILE(g1, g1_urdf());
    MIMIC_REQUIRE_FILE(h1, h1_urdf());
    const RobotMap g1_map =
        mimic::robot::load_robot_map(mimic::robot::builtin_robot_map_path("g1"), mimic::robot::read_urdf_summary(g1));
    EXPECT_DOUBLE_EQ(g1_map.height, 1.32);
    EXPECT_EQ(g1_map.left_foot.link, "left_ankle_roll_link");
    EXPECT_TRUE(g1_map.left_foot.sole.frame.empty());
    EXPECT_DOUBLE_EQ(g1_map.left_foot.sole.offset.z(), -0.035);
    EXPECT_EQ(g1_map.posture.size(), 12u);
    EXPECT_DOUBLE_EQ(posture_angle(g1_map, "left_elbow_joint"), 1.05);

    const RobotMap h1_map =
        mimic::robot::load_robot_map(mimic::robot::builtin_robot_map_path("h1"), mimic::robot::read_urdf_summary(h1));
    EXPECT_DOUBLE_EQ(h1_map.height, 1.80);
    EXPECT_EQ(h1_map.head.link, "torso_link");
    EXPECT_DOUBLE_EQ(h1_map.head.offset.z(), 0.66);
    EXPECT_EQ(h1_map.right_wrist.link, "right_elbow_link");
    EXPECT_TRUE(h1_map.right_wrist.forearm.isApprox(Eigen::Vector3d::UnitX()));
    EXPECT_DOUBLE_EQ(h1_map.left_foot.sole.width, 0.03);
    EXPECT_DOUBLE_EQ(posture_angle(h1_map, "right_shoulder_roll_joint"), -0.17);
}

// The links the guess places must be those of the hand-written map.
void expect_guess_matches(const RobotMap& guess, const RobotMap& map) {
    EXPECT_EQ(guess.head.link, map.head.link);
    EXPECT_EQ(guess.chest.link, map.chest.link);
    EXPECT_EQ(guess.waist.link, map.waist.link);
    EXPECT_EQ(guess.left_wrist.link, map.left_wrist.link);
    EXPECT_EQ(guess.right_wrist.link, map.right_wrist.link);
    EXPECT_EQ(guess.left_foot.link, map.left_foot.link);
    EXPECT_EQ(guess.right_foot.link, map.right_foot.link);
}

TEST(RobotMapGuess, G1LinkNamesGiveTheG1Map) {
    MIMIC_REQUIRE_FILE(g1, g1_urdf());
    const UrdfSummary urdf = summary_by_urdfdom(g1);
    const auto guess = mimic::robot::guess_robot_map(urdf);
    const RobotMap map = mimic::robot::load_robot_map(mimic::robot::builtin_robot_map_path("g1"), urdf);
    expect_guess_matches(guess.map, map);
    ASSERT_EQ(guess.matches.size(), 7u);
    EXPECT_EQ(guess.matches[0], "waist: 'pelvis' (word 'pelvis')");
    EXPECT_EQ(guess.matches[2], "head: 'head_link' (word 'head')");
    EXPECT_EQ(guess.matches[3], "left_wrist: 'left_wrist_yaw_link' (word 'wrist')");
    // No sole frame in the G1 URDF: the map gives an offset.
    EXPECT_TRUE(guess.map.left_foot.sole.frame.empty());
}

TEST(RobotMapGuess, H1FallsBackToTorsoForHeadAndElbowForWrist) {
    MIMIC_REQUIRE_FILE(h1, h1_urdf());
    const UrdfSummary urdf = summary_by_urdfdom(h1);
    const auto guess = mimic::robot::guess_robot_map(urdf);
    const RobotMap map = mimic::robot::load_robot_map(mimic::robot::builtin_robot_map_path("h1"), urdf);
    expect_guess_matches(guess.map, map);
    ASSERT_EQ(guess.matches.size(), 7u);
    EXPECT_EQ(guess.matches[2],
              "head: 'torso_link' (no head or neck link: the head rides on the chest link; give an "
              "offset)");
    EXPECT_EQ(guess.matches[3],
              "left_wrist: 'left_elbow_link' (no wrist, hand or palm link: the end of the arm "
              "chain; give an offset)");
    EXPECT_EQ(guess.matches[6], "right_foot: 'right_ankle_link' (word 'ankle')");
}

TEST(RobotMapGuess, Hrp2GuessFindsTheSameBodiesAndTheSoleFrames) {
    const UrdfSummary urdf = summary_by_urdfdom(hrp2_urdf());
    const auto guess = mimic::robot::guess_robot_map(urdf);
    const RobotMap map = mimic::robot::load_robot_map(mimic::robot::builtin_robot_map_path("hrp2"), urdf);
    // The map names the HEAD_CENTER frame; the guess prefers the body carrying it.
    EXPECT_EQ(guess.map.head.link, "HEAD_LINK1");
    EXPECT_EQ(urdf.body_of(map.head.link), "HEAD_LINK1");
    EXPECT_EQ(guess.map.chest.link, "CHEST_LINK1");
    EXPECT_EQ(guess.map.waist.link, "WAIST");
    EXPECT_EQ(guess.map.left_wrist.link, "LARM_WRIST");
    EXPECT_EQ(guess.map.right_wrist.link, "RARM_WRIST");
    EXPECT_EQ(guess.map.left_foot.link, "LLEG_LINK5");
    EXPECT_EQ(guess.map.left_foot.sole.frame, "LLEG_SOLE");
    EXPECT_EQ(guess.map.right_foot.sole.frame, "RLEG_SOLE");
}

TEST(RobotMapGuess, NamesEveryElementItCannotPlace) {
    const std::string xml = R"(<robot name="legless">
      <link name="base_link"/><link name="torso"/><link name="left_hand"/><link name="right_hand"/>
      <joint name="j0" type="revolute"><parent link="base_link"/><child link="torso"/>
        <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="j1" type="revolute"><parent link="torso"/><child link="left_hand"/>
        <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="j2" type="revolute"><parent link="torso"/><child link="right_hand"/>
        <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    </robot>)";
    const auto model = urdf::parseURDF(xml);
    ASSERT_TRUE(model != nullptr);
    const UrdfSummary urdf = mimic::robot::summarize_urdf(*model, "legless.urdf");
    EXPECT_EQ(error_of([&] { mimic::robot::guess_robot_map(urdf); }),
              "legless.urdf: cannot guess the robot map: no link for 'left_foot' (tried ankle, "
              "foot, sole, knee, shank, shin, calf, leg, thigh, hip on the left side); no link "
              "for 'right_foot' (tried ankle, foot, sole, knee, shank, shin, calf, leg, thigh, "
              "hip on the right side)");
}

TEST(RobotMapGuess, CutsNamesIntoWords) {
    using V = std::vector<std::string>;
    EXPECT_EQ(mimic::robot::link_name_words("LeftHand"), (V{"left", "hand"}));
    EXPECT_EQ(mimic::robot::link_name_words("RLEG_JOINT0"), (V{"rleg", "joint", "0"}));
    EXPECT_EQ(mimic::robot::link_name_words("left_wrist_yaw_link"), (V{"left", "wrist", "yaw", "link"}));
    EXPECT_EQ(mimic::robot::link_name_words("d435_link"), (V{"d", "435", "link"}));
}

// A copy of the HRP-2 map with its posture inline, edited by `edit`, written to a temporary file.
std::string write_map(const std::string& name, void (*edit)(nlohmann::json&)) {
    nlohmann::json map;
    std::ifstream(mimic::robot::builtin_robot_map_path("hrp2")) >> map;
    nlohmann::json posture;
    std::ifstream(mimic::test::source_dir() + "/samples/robots/hrp2.half_sitting.json") >> posture;
    map["posture"] = posture["joints"];
    edit(map);
    const std::string path = mimic::test::temp_dir("robot-map") + "/" + name;
    std::ofstream(path) << map.dump(2);
    return path;
}

class BadRobotMap : public ::testing::Test {
protected:
    std::string load_error(const std::string& path) const {
        return error_of([&] { mimic::robot::load_robot_map(path, urdf_); });
    }
    UrdfSummary urdf_ = mimic::robot::read_urdf_summary(hrp2_urdf());
};

TEST_F(BadRobotMap, InlinePostureCopyStillLoads) {
    const std::string path = write_map("good.map.json", [](nlohmann::json&) {});
    EXPECT_EQ(load_error(path), "");
}

TEST_F(BadRobotMap, WrongLinkName) {
    const std::string path =
        write_map("g1.map.json", [](nlohmann::json& m) { m["head"]["link"] = "head_link"; });
    EXPECT_EQ(load_error(path),
              path + ": key 'head.link': expected a link name of the URDF, 'head_link' is not one");
}

TEST_F(BadRobotMap, MissingKey) {
    const std::string path =
        write_map("missing.map.json", [](nlohmann::json& m) { m.erase("step_limits"); });
    EXPECT_EQ(load_error(path), path + ": key 'step_limits': missing, expected an object "
                                       "{\"max_length\", \"max_width\", \"max_height\"}");
}

TEST_F(BadRobotMap, MissingNestedKey) {
    const std::string path = write_map(
        "nested.map.json", [](nlohmann::json& m) { m["left_foot"]["sole"].erase("width"); });
    EXPECT_EQ(load_error(path),
              path + ": key 'left_foot.sole.width': missing, expected a number of metres");
}

TEST_F(BadRobotMap, WrongType) {
    const std::string path =
        write_map("type.map.json", [](nlohmann::json& m) { m["height"] = "tall"; });
    EXPECT_EQ(load_error(path),
              path + ": key 'height': expected a number of metres in [0.3, 4], 'tall' is not one");
}

TEST_F(BadRobotMap, WrongVectorLength) {
    const std::string path = write_map(
        "vector.map.json", [](nlohmann::json& m) { m["head"]["offset"] = {0.0, 0.1}; });
    EXPECT_EQ(load_error(path), path + ": key 'head.offset': expected an offset in metres [x, y, z] "
                                       "with |each| <= 2, [0.0,0.1] is not one");
}

TEST_F(BadRobotMap, UnknownKey) {
    const std::string path = write_map("typo.map.json", [](nlohmann::json& m) {
        m["step_limits"]["max_lenght"] = 0.3;
    });
    EXPECT_EQ(load_error(path), path + ": key 'step_limits.max_lenght': unknown key, expected one "
                                       "of: max_length, max_width, min_width, max_height, notes");
}

TEST_F(BadRobotMap, SoleFrameOfTheOtherFoot) {
    const std::string path = write_map(
        "sole.map.json", [](nlohmann::json& m) { m["left_foot"]["sole"]["frame"] = "RLEG_SOLE"; });
    EXPECT_EQ(load_error(path), path + ": key 'left_foot.sole.frame': expected a frame fixed to "
                                       "'LLEG_LINK5', 'RLEG_SOLE' is not one");
}

TEST_F(BadRobotMap, SoleWithFrameAndOffset) {
    const std::string path = write_map("both.map.json", [](nlohmann::json& m) {
        m["left_foot"]["sole"]["offset"] = {0.0, 0.0, -0.105};
    });
    EXPECT_EQ(load_error(path), path + ": key 'left_foot.sole.offset': expected no 'offset' beside "
                                       "'frame' (give one of the two), [0.0,0.0,-0.105] is not one");
}

TEST_F(BadRobotMap, PostureOutsideTheJointRange) {
    const std::string path = write_map(
        "range.map.json", [](nlohmann::json& m) { m["posture"]["RLEG_JOINT3"] = -0.2; });
    EXPECT_EQ(load_error(path), path + ": key 'posture.RLEG_JOINT3': expected an angle within the "
                                       "joint range [0, 2.61799] rad, -0.2 is not one");
}

TEST_F(BadRobotMap, PostureOfAFixedJoint) {
    const std::string path = write_map(
        "fixed.map.json", [](nlohmann::json& m) { m["posture"]["RLEG_SOLE_FIXED"] = 0.0; });
    EXPECT_EQ(load_error(path), path + ": key 'posture.RLEG_SOLE_FIXED': expected a moving joint "
                                       "of the URDF, 'RLEG_SOLE_FIXED' is not one");
}

TEST_F(BadRobotMap, PerpendicularWristAxes) {
    const std::string path = write_map("axes.map.json", [](nlohmann::json& m) {
        m["right_wrist"]["arm_normal"] = {0.0, 0.0, 1.0};
    });
    EXPECT_NE(load_error(path).find(path + ": key 'right_wrist.arm_normal': expected a direction "
                                           "perpendicular to 'forearm'"),
              std::string::npos);
}

TEST_F(BadRobotMap, MissingPostureFile) {
    const std::string path = write_map(
        "nofile.map.json", [](nlohmann::json& m) { m["posture"] = "hrp2.half_sitting.json"; });
    EXPECT_EQ(load_error(path), path + ": key 'posture': expected an object or the name of a "
                                       "posture file beside the map, 'hrp2.half_sitting.json' is "
                                       "not one");
}

TEST_F(BadRobotMap, NotJsonIsOneLine) {
    const std::string path = mimic::test::temp_dir("robot-map") + "/broken.map.json";
    std::ofstream(path) << "{\n  \"robot\": \"hrp2\",\n  \"height\": 1.5,,\n}";
    const std::string message = load_error(path);
    EXPECT_EQ(message.rfind(path + ": not valid JSON: parse error at line 3", 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST_F(BadRobotMap, DeepNestingIsRefusedBeforeItReachesTheStack) {
    const std::string path = mimic::test::temp_dir("robot-map") + "/deep.map.json";
    std::ofstream(path) << "{\"height\": " << std::string(5000, '[') << std::string(5000, ']')
                        << "}";
    EXPECT_EQ(load_error(path), path + ": not valid JSON for mimic: nested deeper than 32 levels");
}

// Found by fuzz_robot_map: nlohmann throws out_of_range, not parse_error, for this.
TEST_F(BadRobotMap, NumberBeyondDoubleIsRefused) {
    const std::string path = mimic::test::temp_dir("robot-map") + "/huge.map.json";
    std::ofstream(path) << "{\"robot\": \"hrp2\", \"height\": 1E539}";
    EXPECT_EQ(load_error(path), path + ": not valid JSON: number overflow parsing '1E539'");
}

TEST_F(BadRobotMap, MissingFile) {
    EXPECT_EQ(load_error("/nonexistent/x.map.json"), "/nonexistent/x.map.json: cannot open the file for reading");
}

TEST(UrdfSummary, RefusesANonUrdf) {
    const std::string path = mimic::test::temp_dir("robot-map") + "/not.urdf";
    std::ofstream(path) << "<robot name=\"x\"><link name=\"a\"><joint/></robot>";
    EXPECT_EQ(error_of([&] { mimic::robot::read_urdf_summary(path); }),
              path + ": not a valid URDF (urdfdom refused it)");
}

}  // namespace
