// Guessed robot maps (guess_robot_map + fit_map_to_geometry, through resolve_robot): on Unitree's
// G1 and H1 with their built-in maps set aside (the URDFs copied under another file name), the
// guess finds what the hand-written maps say and retargets the standing trial and cmu_02_05
// within twice the built-in map's RMS figures; on modified URDFs (a wrist frame turned 90 deg
// about z, a frame whose axes fit no arm direction, the whole robot turned so that x is not
// forward) the geometry corrects what the names alone would get wrong.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/pipeline/retarget_take.hpp"
#include "src/retarget/robot_resolution.hpp"
#include "src/retarget/robot_setup.hpp"
#include "src/robot/configuration.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/robot_data.hpp"
#include "src/robot/robot_map.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using mimic::robot::RobotMap;
using mimic::retarget::ResolvedRobot;

std::string g1_urdf() { return mimic::test::data_file("robots/unitree_g1/g1_29dof_rev_1_0.urdf"); }
std::string h1_urdf() { return mimic::test::data_file("robots/unitree_h1/h1_description/urdf/h1.urdf"); }

// The URDF `source` rewritten by `edit`, under a name no built-in map was written for, beside links
// to its meshes so that collision and visual geometry resolve as for the original: G1 names meshes
// relative to its folder (meshes/), H1 as package://h1_description/meshes.
std::string copy_urdf(const std::string& source, const std::string& tag,
                      const std::function<std::string(std::string)>& edit = {}) {
    const fs::path src(source);
    const fs::path dir = mimic::test::temp_dir("robot-map-fit-" + tag);
    fs::path urdf_dir = dir;
    if (src.parent_path().filename() == "urdf") {  // h1_description/urdf/h1.urdf
        const fs::path package = src.parent_path().parent_path();
        urdf_dir = dir / package.filename() / "urdf";
        fs::create_directories(urdf_dir);
        fs::create_directory_symlink(fs::absolute(package / "meshes"), dir / package.filename() / "meshes");
    } else {
        fs::create_directory_symlink(fs::absolute(src.parent_path() / "meshes"), dir / "meshes");
    }
    std::string xml = mimic::test::slurp(source);
    if (edit) xml = edit(xml);
    const fs::path out = urdf_dir / ("guessed_" + tag + ".urdf");
    std::ofstream(out) << xml;
    return out.string();
}

// A fixed child frame `name` of link `parent` at xyz, turned by rpy, inserted before </robot>.
std::string add_frame(std::string xml, const std::string& name, const std::string& parent, const std::string& xyz,
                      const std::string& rpy) {
    const std::string text = "  <link name=\"" + name + "\"/>\n  <joint name=\"" + name + "_joint\" type=\"fixed\">\n" +
                             "    <origin xyz=\"" + xyz + "\" rpy=\"" + rpy + "\"/>\n    <parent link=\"" + parent +
                             "\"/>\n    <child link=\"" + name + "\"/>\n  </joint>\n";
    xml.insert(xml.rfind("</robot>"), text);
    return xml;
}

Eigen::Vector3d parse3(const std::string& s) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();  // an absent attribute is URDF's default, 0 0 0
    std::sscanf(s.c_str(), "%lf %lf %lf", &v.x(), &v.y(), &v.z());
    return v;
}

// A plain scan of URDF text, not std::regex (which trips false -Wmaybe-uninitialized warnings of
// g++ 12 in the sanitizer build). A tag [begin, end) starting at `begin` with '<'.
struct Tag {
    std::size_t begin = std::string::npos, end = std::string::npos;
    bool found() const { return begin != std::string::npos; }
};

Tag find_tag(const std::string& text, const std::string& opening, std::size_t from = 0) {
    Tag t;
    t.begin = text.find(opening, from);
    if (t.begin == std::string::npos) return t;
    t.end = text.find('>', t.begin);
    t.end = t.end == std::string::npos ? text.size() : t.end + 1;
    return t;
}

// The value of attribute `key` in a tag's text ("" when absent).
std::string attribute(const std::string& tag, const std::string& key) {
    const std::size_t at = tag.find(" " + key + "=\"");
    if (at == std::string::npos) return "";
    const std::size_t begin = at + key.size() + 3;
    return tag.substr(begin, tag.find('"', begin) - begin);
}

Eigen::Matrix3d rpy_matrix(const Eigen::Vector3d& rpy) {
    return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
}

std::string origin_text(const Eigen::Vector3d& xyz, const Eigen::Matrix3d& M) {
    const Eigen::Vector3d ypr = M.eulerAngles(2, 1, 0);
    char text[256];
    std::snprintf(text, sizeof text, "<origin xyz=\"%.9g %.9g %.9g\" rpy=\"%.9g %.9g %.9g\"/>", xyz.x(), xyz.y(),
                  xyz.z(), ypr.z(), ypr.y(), ypr.x());
    return text;
}

// Every <origin> in `block` turned by R (about the link's origin), and one added where a joint has
// none (URDF's default is the identity).
std::string turn_origins(std::string block, const Eigen::Matrix3d& R, bool is_joint) {
    if (is_joint && block.find("<origin") == std::string::npos)
        block.insert(block.find('>') + 1, "\n    <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>");
    std::string out;
    std::size_t last = 0;
    for (Tag t = find_tag(block, "<origin"); t.found(); t = find_tag(block, "<origin", t.end)) {
        const std::string tag = block.substr(t.begin, t.end - t.begin);
        const Eigen::Vector3d xyz = R * parse3(attribute(tag, "xyz"));
        const Eigen::Matrix3d M = R * rpy_matrix(parse3(attribute(tag, "rpy")));
        out += block.substr(last, t.begin - last) + origin_text(xyz, M);
        last = t.end;
    }
    return out + block.substr(last);
}

Eigen::Matrix3d yaw(double angle) { return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// The blocks <link name="...">...</link> (not the self-closed ones) and <joint ...>...</joint>, in
// file order: [begin, end) each.
std::vector<Tag> link_and_joint_blocks(const std::string& xml) {
    std::vector<Tag> blocks;
    std::size_t at = 0;
    for (;;) {
        const Tag link = find_tag(xml, "<link name=\"", at), joint = find_tag(xml, "<joint ", at);
        if (!link.found() && !joint.found()) break;
        const bool is_joint = joint.found() && (!link.found() || joint.begin < link.begin);
        const Tag open = is_joint ? joint : link;
        if (xml[open.end - 2] == '/') {  // self-closed: no block
            at = open.end;
            continue;
        }
        const std::string close = is_joint ? "</joint>" : "</link>";
        const std::size_t end = xml.find(close, open.end);
        if (end == std::string::npos) break;
        blocks.push_back({open.begin, end + close.size()});
        at = end + close.size();
    }
    return blocks;
}

// The robot turned inside its root link: the root's own shapes and inertia and every joint leaving
// it turned by `yaw` about z. The robot is the same; its root frame's x no longer points forward.
std::string turn_inside_root(const std::string& xml, const std::string& root, const Eigen::Matrix3d& R) {
    std::string out;
    std::size_t at = 0;
    for (const Tag& t : link_and_joint_blocks(xml)) {
        std::string b = xml.substr(t.begin, t.end - t.begin);
        const bool joint = b.rfind("<joint", 0) == 0;
        const bool root_link = !joint && attribute(b.substr(0, b.find('>')), "name") == root;
        if (root_link || (joint && b.find("<parent link=\"" + root + "\"/>") != std::string::npos)) b = turn_origins(b, R, joint);
        out += xml.substr(at, t.begin - at) + b;
        at = t.end;
    }
    return out + xml.substr(at);
}

// Link `link`'s frame turned by R (its parent joint's origin turned by R on the right), with its
// shapes, inertia and child joints turned back inside it and the joint axis expressed in the new
// frame: the robot is the same, the link's x and y point elsewhere.
std::string turn_link_frame(const std::string& xml, const std::string& link, const Eigen::Matrix3d& R) {
    std::string out = turn_inside_root(xml, link, R.transpose());
    for (const Tag& t : link_and_joint_blocks(out)) {
        std::string block = out.substr(t.begin, t.end - t.begin);
        if (block.rfind("<joint", 0) != 0 || block.find("<child link=\"" + link + "\"/>") == std::string::npos) continue;
        if (const Tag o = find_tag(block, "<origin"); o.found()) {
            const std::string tag = block.substr(o.begin, o.end - o.begin);
            const Eigen::Matrix3d M = rpy_matrix(parse3(attribute(tag, "rpy"))) * R;
            block.replace(o.begin, o.end - o.begin, origin_text(parse3(attribute(tag, "xyz")), M));
        }
        if (const Tag a = find_tag(block, "<axis"); a.found()) {
            const Eigen::Vector3d v = R.transpose() * parse3(attribute(block.substr(a.begin, a.end - a.begin), "xyz"));
            char text[256];
            std::snprintf(text, sizeof text, "<axis xyz=\"%.9g %.9g %.9g\"/>", v.x(), v.y(), v.z());
            block.replace(a.begin, a.end - a.begin, text);
        }
        return out.replace(t.begin, t.end - t.begin, block);
    }
    return out;
}

// The world direction of a map direction, at q = 0.
Eigen::Vector3d world(const mimic::robot::RobotModel& model, const std::string& link, const Eigen::Vector3d& d) {
    mimic::robot::RobotData data(model);
    mimic::robot::forward_kinematics(model, data, mimic::robot::neutral_configuration(model));
    return data.oMf[std::size_t(model.frame_index(link))].R * d;
}

bool has_line(const std::vector<std::string>& lines, const std::string& part) {
    return std::any_of(lines.begin(), lines.end(), [&](const auto& l) { return l.find(part) != std::string::npos; });
}

double posture_angle(const RobotMap& map, const std::string& joint) {
    for (const auto& [name, angle] : map.posture)
        if (name == joint) return angle;
    return 0.0;
}

// The guess against the hand-written map: the same links, the same axes, points within a few cm.
void expect_like_builtin(const ResolvedRobot& r, const RobotMap& b) {
    ASSERT_TRUE(r.guessed) << r.map_origin;
    const RobotMap& g = r.map;
    for (const auto& [ge, be, name] : {std::tuple{&g.head, &b.head, "head"}, std::tuple{&g.chest, &b.chest, "chest"},
                                       std::tuple{&g.waist, &b.waist, "waist"}}) {
        EXPECT_EQ(ge->link, be->link) << name;
        EXPECT_TRUE(ge->forward.isApprox(be->forward, 1e-9)) << name << ": " << ge->forward.transpose();
        EXPECT_LT((ge->offset - be->offset).norm(), 0.03) << name << ": " << ge->offset.transpose();
    }
    for (const auto& [gw, bw, name] : {std::tuple{&g.left_wrist, &b.left_wrist, "left_wrist"},
                                       std::tuple{&g.right_wrist, &b.right_wrist, "right_wrist"}}) {
        EXPECT_EQ(gw->link, bw->link) << name;
        EXPECT_TRUE(gw->forearm.isApprox(bw->forearm, 1e-9)) << name << ": " << gw->forearm.transpose();
        EXPECT_TRUE(gw->arm_normal.isApprox(bw->arm_normal, 1e-9)) << name << ": " << gw->arm_normal.transpose();
        EXPECT_LT((gw->offset - bw->offset).norm(), 0.02) << name << ": " << gw->offset.transpose();
    }
    for (const auto& [gf, bf, name] : {std::tuple{&g.left_foot, &b.left_foot, "left_foot"},
                                       std::tuple{&g.right_foot, &b.right_foot, "right_foot"}}) {
        EXPECT_EQ(gf->link, bf->link) << name;
        EXPECT_LT((gf->sole.offset - bf->sole.offset).norm(), 0.01) << name << ": " << gf->sole.offset.transpose();
        EXPECT_NEAR(gf->sole.length, bf->sole.length, 0.025) << name;
        EXPECT_NEAR(gf->sole.width, bf->sole.width, 0.015) << name;
        EXPECT_LT((gf->sole.center - bf->sole.center).norm(), 0.01) << name;
    }
    EXPECT_NEAR(g.height, b.height, 0.03 * b.height);
    for (const char* side : {"left", "right"}) {
        const std::string knee = std::string(side) + "_knee_joint", elbow = std::string(side) + "_elbow_joint";
        EXPECT_NEAR(posture_angle(g, knee), posture_angle(b, knee), 0.1) << knee;
        EXPECT_NEAR(posture_angle(g, elbow), posture_angle(b, elbow), 0.2) << elbow;
    }
}

TEST(RobotMapFit, G1GuessIsTheHandWrittenMap) {
    MIMIC_REQUIRE_FILE(urdf, g1_urdf());
    const ResolvedRobot r = mimic::retarget::resolve_robot(copy_urdf(urdf, "g1"), "");
    expect_like_builtin(r, mimic::robot::builtin_robot_map("g1"));
    EXPECT_TRUE(has_line(r.guess_lines, "corrected: left_wrist.forearm [0, 0, -1] -> [1, 0, 0]"));
    EXPECT_TRUE(has_line(r.guess_lines, "corrected: left_wrist.arm_normal [0, 1, 0] -> [0, -1, 0]"));
}

TEST(RobotMapFit, H1GuessIsTheHandWrittenMap) {
    MIMIC_REQUIRE_FILE(urdf, h1_urdf());
    const ResolvedRobot r = mimic::retarget::resolve_robot(copy_urdf(urdf, "h1"), "");
    expect_like_builtin(r, mimic::robot::builtin_robot_map("h1"));
    EXPECT_TRUE(has_line(r.guess_lines, "corrected: right_wrist.offset [0, 0, 0] -> [0.216, 0, 0]"));
}

// The figures compared, each an RMS over the take.
struct Figures {
    double com_m, head_m, left_wrist_m, right_wrist_m, head_deg;
};

Figures retarget_figures(const std::string& robot, const std::string& map, const std::string& take, const std::string& tag) {
    const auto setup = mimic::retarget::load_robot_setup(robot, map, "");
    const std::string out = mimic::test::temp_dir("robot-map-fit-run-" + tag);
    const auto s = mimic::pipeline::retarget_take(take, setup, {}, out);
    const auto& m = s.metrics;
    // metrics.json holds the same figures: check one so the test measures what a user reads.
    const auto j = nlohmann::json::parse(mimic::test::slurp(out + "/metrics.json"));
    EXPECT_NEAR(j["rms"]["head_position_m"]["total"].get<double>(), m.head_position.norm.rms(), 1e-9);
    fs::remove_all(out);
    return {m.com.norm.rms(), m.head_position.norm.rms(), m.left_wrist.position.norm.rms(),
            m.right_wrist.position.norm.rms(), m.head.angle_deg.rms()};
}

// The map file `map` with the knees bent by `d` more (hips and ankles taking half each, the sole
// staying flat), written beside `dir`.
std::string knees_bent(const RobotMap& map, double d, const std::string& tag) {
    nlohmann::json j = mimic::robot::robot_map_to_json(map);
    j.erase("urdf");
    for (auto& [joint, angle] : j["posture"].items()) {
        if (joint.find("knee") != std::string::npos) angle = angle.get<double>() + d;
        if (joint.find("hip_pitch") != std::string::npos || joint.find("ankle_pitch") != std::string::npos ||
            joint.ends_with("ankle_joint"))
            angle = angle.get<double>() - d / 2;
    }
    const std::string path = mimic::test::temp_dir("robot-map-fit-map-" + tag) + "/map.json";
    std::ofstream(path) << j.dump(2);
    return path;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// A map's figures on a take. On the standing trial one run. On cmu_02_05 (fast arm swings, 60% of
// the frames above 1 m/s at the hands) the feet-fixed IK is chaotic in its starting posture: the
// built-in G1 map gives the right wrist 23 mm, and 84 to 139 mm with its knees 0.01 or 0.02 rad
// more or less bent (the chest turns away for a few hundred frames on another branch). There the
// figure is the median over the five starting postures d = 0, +-0.01, +-0.02 rad, for both maps.
Figures figures(const std::string& robot, const RobotMap& map, const std::string& take, bool spread, const std::string& tag) {
    std::vector<Figures> runs;
    for (const double d : spread ? std::vector<double>{0.0, -0.01, 0.01, -0.02, 0.02} : std::vector<double>{0.0}) {
        const std::string t = tag + (d < 0 ? "m" : "p") + std::to_string(int(std::round(std::abs(d) * 100)));
        runs.push_back(retarget_figures(robot, knees_bent(map, d, t), take, t));
    }
    auto med = [&](double Figures::*f) {
        std::vector<double> v;
        for (const auto& r : runs) v.push_back(r.*f);
        return median(v);
    };
    return {med(&Figures::com_m), med(&Figures::head_m), med(&Figures::left_wrist_m), med(&Figures::right_wrist_m),
            med(&Figures::head_deg)};
}

// Twice the built-in figure, or the built-in figure plus 2 mm / 2 deg where it is about zero (the
// G1 tracks the standing trial to 0.00 mm: twice zero would refuse any other map).
void expect_within_twice(const Figures& guess, const Figures& builtin, const std::string& what) {
    std::printf("%-22s guess vs built-in: CoM %.2f / %.2f mm, head %.2f / %.2f mm, %.1f / %.1f deg, wrists %.1f / %.1f and "
                "%.1f / %.1f mm\n",
                what.c_str(), 1e3 * guess.com_m, 1e3 * builtin.com_m, 1e3 * guess.head_m, 1e3 * builtin.head_m,
                guess.head_deg, builtin.head_deg, 1e3 * guess.left_wrist_m, 1e3 * builtin.left_wrist_m,
                1e3 * guess.right_wrist_m, 1e3 * builtin.right_wrist_m);
    auto bound = [](double b, double floor) { return std::max(2.0 * b, b + floor); };
    EXPECT_LE(guess.com_m, bound(builtin.com_m, 0.002)) << what;
    EXPECT_LE(guess.head_m, bound(builtin.head_m, 0.002)) << what;
    EXPECT_LE(guess.left_wrist_m, bound(builtin.left_wrist_m, 0.002)) << what;
    EXPECT_LE(guess.right_wrist_m, bound(builtin.right_wrist_m, 0.002)) << what;
    EXPECT_LE(guess.head_deg, bound(builtin.head_deg, 2.0)) << what;
}

void check_robot(const std::string& urdf, const std::string& name) {
    const std::string copy = copy_urdf(urdf, name + "-run");
    const RobotMap guess = mimic::retarget::resolve_robot(copy, "").map;
    const RobotMap builtin = mimic::robot::builtin_robot_map(name);
    for (const auto& [take, spread] : {std::pair{"pig_static_trial.c3d", false}, std::pair{"cmu_02_05.c3d", true}}) {
        const std::string file = mimic::test::data_file(std::string("mocap/") + take);
        if (file.empty()) GTEST_SKIP() << "test data missing: mocap/" << take << " under ../shared/data";
        const Figures b = figures(urdf, builtin, file, spread, name + "-b");
        const Figures g = figures(copy, guess, file, spread, name + "-g");
        expect_within_twice(g, b, name + " " + take);
    }
}

TEST(RobotMapFit, G1GuessRetargetsWithinTwiceTheBuiltInMap) {
    MIMIC_REQUIRE_FILE(urdf, g1_urdf());
    check_robot(urdf, "g1");
}

TEST(RobotMapFit, H1GuessRetargetsWithinTwiceTheBuiltInMap) {
    MIMIC_REQUIRE_FILE(urdf, h1_urdf());
    check_robot(urdf, "h1");
}

// Talos's case: the names pick a force-torque frame at the wrist turned 90 deg about z. H1 with
// such a frame (named like Talos's, at the built-in map's wrist point): the guess takes it, and
// its axes, set from the arm, point where the built-in map's do.
TEST(RobotMapFit, WristFrameTurnedAboutZGetsAxesFromTheArm) {
    MIMIC_REQUIRE_FILE(urdf, h1_urdf());
    const std::string copy = copy_urdf(urdf, "h1-ft", [](std::string xml) {
        xml = add_frame(xml, "wrist_left_ft_link", "left_elbow_link", "0.22 0 -0.018", "0 0 1.5707963267948966");
        return add_frame(xml, "wrist_right_ft_link", "right_elbow_link", "0.22 0 -0.018", "0 0 1.5707963267948966");
    });
    const ResolvedRobot r = mimic::retarget::resolve_robot(copy, "");
    const RobotMap builtin = mimic::robot::builtin_robot_map("h1");
    for (const auto& [gw, bw] : {std::pair{&r.map.left_wrist, &builtin.left_wrist}, std::pair{&r.map.right_wrist, &builtin.right_wrist}}) {
        EXPECT_EQ(gw->link.substr(gw->link.size() - 7), "ft_link");
        EXPECT_LT((world(r.model, gw->link, gw->forearm) - world(r.model, bw->link, bw->forearm)).norm(), 1e-6);
        EXPECT_LT((world(r.model, gw->link, gw->arm_normal) - world(r.model, bw->link, bw->arm_normal)).norm(), 1e-6);
        EXPECT_LT(gw->offset.norm(), 1e-9);
    }
    // In the turned frame the forearm is -y, not the name guess's -z nor the built-in +x.
    EXPECT_TRUE(r.map.left_wrist.forearm.isApprox(Eigen::Vector3d(0, -1, 0), 1e-9)) << r.map.left_wrist.forearm.transpose();
    EXPECT_TRUE(has_line(r.guess_lines, "corrected: left_wrist.forearm [0, 0, -1] -> [0, -1, 0]"));
    // And it retargets the standing trial within twice the built-in map's figures.
    MIMIC_REQUIRE_FILE(take, mimic::test::data_file("mocap/pig_static_trial.c3d"));
    const Figures turned = retarget_figures(copy, "", take, "h1-ft");
    const Figures plain = retarget_figures(urdf, "", take, "h1-builtin");
    expect_within_twice(turned, plain, "h1 ft frames static");
}

// A frame on the wrist's body whose axes fit no arm direction (turned 30 deg about the forearm)
// loses to the body's own frame, which the guess then reports as corrected.
TEST(RobotMapFit, PicksTheFrameWhoseAxesFitTheArm) {
    MIMIC_REQUIRE_FILE(urdf, h1_urdf());
    const std::string copy = copy_urdf(urdf, "h1-tilted", [](std::string xml) {
        xml = add_frame(xml, "left_wrist_ft_link", "left_elbow_link", "0.22 0 0", "0.5236 0 0");
        return add_frame(xml, "right_wrist_ft_link", "right_elbow_link", "0.22 0 0", "0.5236 0 0");
    });
    const ResolvedRobot r = mimic::retarget::resolve_robot(copy, "");
    EXPECT_EQ(r.map.left_wrist.link, "left_elbow_link");
    EXPECT_EQ(r.map.right_wrist.link, "right_elbow_link");
    EXPECT_TRUE(r.map.left_wrist.forearm.isApprox(Eigen::Vector3d(1, 0, 0), 1e-9));
    EXPECT_TRUE(r.map.left_wrist.arm_normal.isApprox(Eigen::Vector3d(0, -1, 0), 1e-9));
    // The wrist point stays where the names put it, now given in the body's frame.
    EXPECT_LT((r.map.left_wrist.offset - Eigen::Vector3d(0.22, 0, 0)).norm(), 1e-6);
    EXPECT_TRUE(has_line(r.guess_lines, "corrected: left_wrist.link 'left_wrist_ft_link' -> 'left_elbow_link'"));
}

// The whole G1 turned inside its pelvis by 90 deg about z: the pelvis frame's x points to the
// robot's right. The guess finds forward from the feet and the head, gives the waist's forward in
// the pelvis frame, the setup turns the base to face the performer, and the standing trial
// retargets as on the plain G1.
TEST(RobotMapFit, RobotTurnedSoThatXIsNotForward) {
    MIMIC_REQUIRE_FILE(urdf, g1_urdf());
    const std::string copy =
        copy_urdf(urdf, "g1-turned", [](const std::string& xml) { return turn_inside_root(xml, "pelvis", yaw(std::numbers::pi / 2)); });
    const ResolvedRobot r = mimic::retarget::resolve_robot(copy, "");
    // Turned by +90 deg, the robot faces the pelvis frame's +y; every other link keeps its x forward.
    EXPECT_TRUE(r.map.waist.forward.isApprox(Eigen::Vector3d(0, 1, 0), 1e-9)) << r.map.waist.forward.transpose();
    EXPECT_TRUE(r.map.chest.forward.isApprox(Eigen::Vector3d(1, 0, 0), 1e-9)) << r.map.chest.forward.transpose();
    EXPECT_TRUE(has_line(r.guess_lines, "corrected: waist.forward [1, 0, 0] -> [0, 1, 0]"));
    expect_like_builtin(r, [] {
        RobotMap b = mimic::robot::builtin_robot_map("g1");
        b.waist.forward = Eigen::Vector3d(0, 1, 0);
        return b;
    }());
    MIMIC_REQUIRE_FILE(take, mimic::test::data_file("mocap/pig_static_trial.c3d"));
    const Figures turned = retarget_figures(copy, "", take, "g1-turned");
    const Figures builtin = retarget_figures(urdf, "", take, "g1-builtin");
    expect_within_twice(turned, builtin, "g1 turned static");
}

// HRP-2 copied under another name (no data folder needed): the guess finds its sole frames and
// their size from the collision boxes, and its straight arms' axes, as the built-in map has them.
TEST(RobotMapFit, Hrp2CopyGetsItsSolesAndWristAxes) {
    const std::string dir = mimic::test::temp_dir("robot-map-fit-hrp2");
    const std::string copy = dir + "/my_hrp2.urdf";
    fs::copy_file(mimic::test::source_dir() + "/samples/robots/hrp2.urdf", copy);
    const ResolvedRobot r = mimic::retarget::resolve_robot(copy, "");
    const RobotMap b = mimic::robot::builtin_robot_map("hrp2");
    ASSERT_TRUE(r.guessed);
    EXPECT_EQ(r.map.left_foot.sole.frame, "LLEG_SOLE");
    EXPECT_NEAR(r.map.left_foot.sole.length, b.left_foot.sole.length, 0.005);
    EXPECT_NEAR(r.map.left_foot.sole.width, b.left_foot.sole.width, 0.005);
    EXPECT_LT((r.map.right_foot.sole.center - b.right_foot.sole.center).norm(), 0.005);
    EXPECT_NEAR(r.map.height, b.height, 0.02);
    for (const auto* w : {&r.map.left_wrist, &r.map.right_wrist}) {
        EXPECT_TRUE(w->forearm.isApprox(b.left_wrist.forearm, 1e-9)) << w->forearm.transpose();
        EXPECT_TRUE(w->arm_normal.isApprox(b.left_wrist.arm_normal, 1e-9)) << w->arm_normal.transpose();
    }
    // What inspect --write-map saves reads back as the same map.
    const std::string saved = dir + "/guess.map.json";
    std::ofstream(saved) << mimic::robot::robot_map_to_json(r.map).dump(2);
    const RobotMap back = mimic::robot::load_robot_map(saved, r.summary);
    EXPECT_EQ(back.left_wrist.link, r.map.left_wrist.link);
    EXPECT_TRUE(back.head.offset.isApprox(r.map.head.offset, 1e-12));
    EXPECT_EQ(back.posture, r.map.posture);
    fs::remove_all(dir);
}

// `retarget` and `batch` say on stdout that the map was guessed, with one line per element;
// `robot inspect --frames` lists every link's origin and axes.
TEST(RobotMapFit, CommandsSayTheMapWasGuessed) {
    MIMIC_REQUIRE_FILE(urdf, g1_urdf());
    MIMIC_REQUIRE_FILE(take, mimic::test::data_file("mocap/pig_static_trial.c3d"));
    using mimic::test::quoted;
    const std::string copy = copy_urdf(urdf, "g1-cli");
    const std::string dir = mimic::test::temp_dir("robot-map-fit-cli");
    std::string out;
    ASSERT_EQ(mimic::test::run_command(quoted(mimic::test::cli_path()) + " retarget " + quoted(take) + " --robot " +
                                           quoted(copy) + " -o " + quoted(dir + "/one") + " 2>/dev/null",
                                       &out),
              0)
        << out;
    EXPECT_EQ(out.rfind("robot map guessed from ", 0), 0u) << out;
    for (const char* element : {"  head: 'head_link'", "  chest: 'torso_link'", "  waist: 'pelvis'",
                                "  left_wrist: 'left_wrist_yaw_link'", "  right_foot: 'right_ankle_roll_link'"})
        EXPECT_NE(out.find(element), std::string::npos) << element << "\n" << out;
    ASSERT_EQ(mimic::test::run_command(quoted(mimic::test::cli_path()) + " batch " + quoted(take) + " --robot " +
                                           quoted(copy) + " --jobs 1 -o " + quoted(dir + "/batch") + " 2>/dev/null",
                                       &out),
              0)
        << out;
    EXPECT_EQ(out.rfind("robot map guessed from ", 0), 0u) << out;
    EXPECT_NE(out.find("  left_wrist: 'left_wrist_yaw_link'"), std::string::npos) << out;
    ASSERT_EQ(mimic::test::run_command(quoted(mimic::test::cli_path()) + " robot inspect " + quoted(copy) + " --frames", &out), 0)
        << out;
    // The frame's line: its name, origin, three axes and the body it is on.
    const std::size_t line_at = out.find("\n  left_rubber_hand ");
    ASSERT_NE(line_at, std::string::npos) << out;
    const std::string line = out.substr(line_at + 1, out.find('\n', line_at + 1) - line_at - 1);
    for (const char* part : {" [", "]  x [", "] y [", "] z [", "]  [on left_wrist_yaw_link]"})
        EXPECT_NE(line.find(part), std::string::npos) << part << " in " << line;
    fs::remove_all(dir);
}

// G1's ankle roll links (the feet) with their frames turned 90 deg about z: the foot link's x now
// points to the robot's side. The sole rectangle, measured in the link's own x and y, is the same
// on the floor, the toes check does not complain, and the standing trial retargets as before.
TEST(RobotMapFit, FootFramesTurnedAboutZKeepTheirSole) {
    MIMIC_REQUIRE_FILE(urdf, g1_urdf());
    const std::string copy = copy_urdf(urdf, "g1-feet", [](std::string xml) {
        xml = turn_link_frame(xml, "left_ankle_roll_link", yaw(std::numbers::pi / 2));
        return turn_link_frame(xml, "right_ankle_roll_link", yaw(std::numbers::pi / 2));
    });
    const ResolvedRobot r = mimic::retarget::resolve_robot(copy, "");
    const RobotMap b = mimic::robot::builtin_robot_map("g1");
    for (const auto* foot : {&r.map.left_foot, &r.map.right_foot}) {
        // The length (0.17 m heel to toe) now lies along the link's y.
        EXPECT_NEAR(foot->sole.width, b.left_foot.sole.length, 0.025);
        EXPECT_NEAR(foot->sole.length, b.left_foot.sole.width, 0.015);
        EXPECT_NEAR(world(r.model, foot->link, Eigen::Vector3d(foot->sole.center.x(), foot->sole.center.y(), 0)).x(),
                    b.left_foot.sole.center.x(), 0.01);
    }
    EXPECT_FALSE(has_line(r.guess_lines, "toes point")) << r.guess_lines.size();
    MIMIC_REQUIRE_FILE(take, mimic::test::data_file("mocap/pig_static_trial.c3d"));
    const Figures turned = retarget_figures(copy, "", take, "g1-feet");
    const Figures builtin = retarget_figures(urdf, "", take, "g1-feet-builtin");
    expect_within_twice(turned, builtin, "g1 feet turned static");
}

// G1's wrist links themselves turned 90 deg about z (the joint into them and everything on them
// compensated): the forearm and arm-normal axes found in the turned frames point where the
// built-in map's point in the original ones.
TEST(RobotMapFit, WristLinksTurnedAboutZGetTheirAxesFromTheArm) {
    MIMIC_REQUIRE_FILE(urdf, g1_urdf());
    const std::string copy = copy_urdf(urdf, "g1-wrists", [](std::string xml) {
        xml = turn_link_frame(xml, "left_wrist_yaw_link", yaw(std::numbers::pi / 2));
        return turn_link_frame(xml, "right_wrist_yaw_link", yaw(std::numbers::pi / 2));
    });
    const ResolvedRobot r = mimic::retarget::resolve_robot(copy, "");
    const ResolvedRobot plain = mimic::retarget::resolve_robot(urdf, "");  // the built-in map
    for (const auto& [gw, bw] : {std::pair{&r.map.left_wrist, &plain.map.left_wrist},
                                 std::pair{&r.map.right_wrist, &plain.map.right_wrist}}) {
        EXPECT_LT((world(r.model, gw->link, gw->forearm) - world(plain.model, bw->link, bw->forearm)).norm(), 1e-6);
        EXPECT_LT((world(r.model, gw->link, gw->arm_normal) - world(plain.model, bw->link, bw->arm_normal)).norm(), 1e-6);
    }
    // The turned frame's y is the forearm now (the built-in x turned by -90 deg).
    EXPECT_TRUE(r.map.left_wrist.forearm.isApprox(Eigen::Vector3d(0, -1, 0), 1e-9)) << r.map.left_wrist.forearm.transpose();
}

}  // namespace
