// RobotModel loading from URDF: DoF, joint names and limits, masses, frames, mesh resolution and errors
// on the public Unitree G1 and H1 models and on small URDF strings.
#include "src/robot/robot_model.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "formats/format_error.hpp"
#include "formats/text_file.hpp"
#include "src/robot/configuration.hpp"
#include "src/robot/urdf_joint_order.hpp"
#include "tests/test_support.hpp"

namespace mimic::robot {
namespace {

const char* kG1 = "robots/unitree_g1/g1_29dof_rev_1_0.urdf";
const char* kH1 = "robots/unitree_h1/h1_description/urdf/h1.urdf";

std::string read_text(const std::string& path) { return mimic::read_text_file(path); }

// Sum of every <mass value="..."/> in the URDF text (outside comments). A plain scan: g++ 12's
// std::regex trips -Wmaybe-uninitialized in the sanitizer build.
double sum_of_urdf_masses(const std::string& text) {
    std::string plain;
    for (std::size_t i = 0; i < text.size();) {
        if (text.compare(i, 4, "<!--") == 0) {
            const std::size_t end = text.find("-->", i);
            i = end == std::string::npos ? text.size() : end + 3;
        } else {
            plain += text[i++];
        }
    }
    double sum = 0.0;
    for (std::size_t at = plain.find("<mass"); at != std::string::npos; at = plain.find("<mass", at + 1)) {
        const std::size_t value = plain.find("value=\"", at);
        if (value != std::string::npos) sum += std::stod(plain.substr(value + 7));
    }
    return sum;
}

bool has_warning(const RobotModel& m, const std::string& part) {
    for (const std::string& w : m.warnings)
        if (w.find(part) != std::string::npos) return true;
    return false;
}

TEST(RobotModel, G1DegreesOfFreedomJointsAndLimits) {
    MIMIC_REQUIRE_FILE(path, test::data_file(kG1));
    const RobotModel m = load_urdf_file(path);
    EXPECT_EQ(m.name, "g1_29dof_rev_1_0");
    EXPECT_EQ(m.num_joints(), 29);
    EXPECT_EQ(m.nv, 35);
    EXPECT_EQ(m.nq, 36);
    EXPECT_EQ(m.bodies[0].name, "pelvis");
    EXPECT_EQ(m.num_bodies(), 30);
    // Every URDF link is a frame, fixed ones included (39 links in the file).
    EXPECT_EQ(m.frames.size(), 39u);
    for (const char* name : {"imu_in_torso", "imu_in_pelvis", "left_rubber_hand", "right_rubber_hand", "head_link"})
        EXPECT_GE(m.find_frame(name), 0) << name;
    EXPECT_EQ(m.frames[static_cast<std::size_t>(m.frame_index("imu_in_torso"))].body,
              m.frames[static_cast<std::size_t>(m.frame_index("torso_link"))].body);

    // Values read from the URDF text.
    const Joint& knee = m.joints[static_cast<std::size_t>(m.joint_index("left_knee_joint"))];
    EXPECT_EQ(knee.type, "revolute");
    EXPECT_DOUBLE_EQ(knee.lower, -0.087267);
    EXPECT_DOUBLE_EQ(knee.upper, 2.8798);
    EXPECT_DOUBLE_EQ(knee.effort, 139.0);
    EXPECT_DOUBLE_EQ(knee.velocity, 20.0);
    EXPECT_EQ(m.bodies[static_cast<std::size_t>(knee.body)].kind, JointKind::RevoluteY);
    const Joint& waist = m.joints[static_cast<std::size_t>(m.joint_index("waist_yaw_joint"))];
    EXPECT_DOUBLE_EQ(waist.lower, -2.618);
    EXPECT_DOUBLE_EQ(waist.upper, 2.618);
    EXPECT_DOUBLE_EQ(waist.effort, 88.0);
    EXPECT_DOUBLE_EQ(waist.velocity, 32.0);
    const Joint& wrist = m.joints[static_cast<std::size_t>(m.joint_index("right_wrist_yaw_joint"))];
    EXPECT_DOUBLE_EQ(wrist.upper, 1.614429558);
    EXPECT_DOUBLE_EQ(wrist.effort, 5.0);

    // Index layout: joint j moves body j + 1, q index 7 + j, v index 6 + j; parents come first.
    for (int j = 0; j < m.num_joints(); ++j) {
        const Joint& joint = m.joints[static_cast<std::size_t>(j)];
        EXPECT_EQ(joint.body, j + 1);
        EXPECT_EQ(joint.iq, 7 + j);
        EXPECT_EQ(joint.iv, 6 + j);
        EXPECT_LT(m.bodies[static_cast<std::size_t>(joint.body)].parent, joint.body);
    }

    // Mass: sum of <mass> values in the text (33.34114202 kg), merged fixed links included.
    const double urdf_mass = sum_of_urdf_masses(read_text(path));
    EXPECT_NEAR(urdf_mass, 33.34114202, 1e-9);
    EXPECT_NEAR(m.total_mass, urdf_mass, 1e-12);
    double body_sum = 0.0;
    for (const Body& b : m.bodies) body_sum += b.inertia.mass;
    EXPECT_NEAR(body_sum, urdf_mass, 1e-12);
    EXPECT_NEAR(m.subtree_mass[0], urdf_mass, 1e-12);

    // Links without <inertial> are listed; meshes are relative to the URDF folder and all present.
    EXPECT_TRUE(has_warning(m, "link 'imu_in_torso' has no <inertial>"));
    EXPECT_FALSE(has_warning(m, "not found"));
    ASSERT_FALSE(m.meshes.empty());
    for (const VisualMesh& mesh : m.meshes) EXPECT_FALSE(mesh.path.empty()) << mesh.uri;
}

TEST(RobotModel, MergedInertiaIsPositiveDefinite) {
    MIMIC_REQUIRE_FILE(path, test::data_file(kG1));
    const RobotModel m = load_urdf_file(path);
    for (const Body& b : m.bodies) {
        if (b.inertia.mass == 0.0) continue;
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(b.inertia.inertia_com);
        EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << b.name;
        EXPECT_LT((b.inertia.inertia_com - b.inertia.inertia_com.transpose()).norm(), 1e-15) << b.name;
    }
}

TEST(RobotModel, H1PackageMeshesResolveThroughSearchPath) {
    MIMIC_REQUIRE_FILE(path, test::data_file(kH1));
    const RobotModel without = load_urdf_file(path);
    EXPECT_EQ(without.num_joints(), 19);
    EXPECT_EQ(without.nv, 25);
    EXPECT_TRUE(has_warning(without, "mesh 'package://h1_description/meshes/pelvis.STL' not found"));

    // The package root folder contains h1_description/.
    UrdfOptions options;
    options.package_paths = {test::data_dir() + "/robots/unitree_h1"};
    const RobotModel with = load_urdf_file(path, options);
    EXPECT_FALSE(has_warning(with, "not found"));
    ASSERT_FALSE(with.meshes.empty());
    const VisualMesh& pelvis = with.meshes.front();
    EXPECT_EQ(pelvis.link, "pelvis");
    EXPECT_EQ(pelvis.uri, "package://h1_description/meshes/pelvis.STL");
    EXPECT_EQ(pelvis.path, test::data_dir() + "/robots/unitree_h1/h1_description/meshes/pelvis.STL");

    // A search path that is the package folder itself also works.
    options.package_paths = {"/nonexistent", test::data_dir() + "/robots/unitree_h1/h1_description/"};
    const RobotModel direct = load_urdf_file(path, options);
    EXPECT_FALSE(has_warning(direct, "not found"));
    EXPECT_NEAR(direct.total_mass, sum_of_urdf_masses(read_text(path)), 1e-12);
    EXPECT_NEAR(direct.total_mass, 59.338, 1e-9);
}

const char* kTwoLinkUrdf = R"(<?xml version="1.0"?>
<robot name="two">
  <link name="base">
    <inertial><origin xyz="0 0 0.1"/><mass value="2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <visual><geometry><mesh filename="meshes/missing_part.stl"/></geometry></visual>
  </link>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="tool"/>
  <joint name="shoulder" type="continuous">
    <parent link="base"/><child link="arm"/><origin xyz="0 0 0.5"/><axis xyz="0 0 2"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="arm"/><child link="tool"/><origin xyz="0.3 0 0"/>
  </joint>
</robot>)";

TEST(RobotModel, StringLoadingMissingMeshAndContinuousJoint) {
    const RobotModel m = load_urdf_string(kTwoLinkUrdf, "two.urdf", "/nonexistent_dir");
    EXPECT_EQ(m.source, "two.urdf");
    EXPECT_EQ(m.num_joints(), 1);
    EXPECT_EQ(m.nq, 8);
    const Joint& shoulder = m.joints[0];
    EXPECT_EQ(shoulder.type, "continuous");
    EXPECT_TRUE(std::isinf(shoulder.lower) && shoulder.lower < 0.0);
    EXPECT_TRUE(std::isinf(shoulder.upper) && shoulder.upper > 0.0);
    EXPECT_EQ(m.bodies[1].kind, JointKind::RevoluteZ);  // axis normalized from (0 0 2)
    EXPECT_TRUE(has_warning(m, "link 'base': mesh 'meshes/missing_part.stl' not found"));
    EXPECT_TRUE(has_warning(m, "link 'tool' has no <inertial>: zero mass"));
    ASSERT_EQ(m.meshes.size(), 1u);
    EXPECT_EQ(m.meshes[0].path, "");
    const int tool = m.frame_index("tool");
    EXPECT_EQ(m.frames[static_cast<std::size_t>(tool)].body, 1);
    EXPECT_TRUE(m.frames[static_cast<std::size_t>(tool)].placement.p.isApprox(Eigen::Vector3d(0.3, 0, 0)));
    EXPECT_DOUBLE_EQ(m.total_mass, 3.0);
    EXPECT_DOUBLE_EQ(m.subtree_mass[1], 1.0);
    EXPECT_TRUE(m.bodies[0].inertia.com.isApprox(Eigen::Vector3d(0, 0, 0.1)));

    const Eigen::VectorXd q = neutral_configuration(m);
    EXPECT_EQ(q.size(), 8);
    EXPECT_DOUBLE_EQ(q[3], 1.0);
}

TEST(RobotModel, ErrorsNameTheSourceAndTheProblem) {
    try {
        (void)load_urdf_string("<robot name='x'><link name='a'/><joint", "bad.urdf");
        FAIL() << "no error";
    } catch (const FormatError& e) {
        EXPECT_EQ(e.file(), "bad.urdf");
        EXPECT_NE(std::string(e.what()).find("bad.urdf: URDF parse error"), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
    try {
        (void)load_urdf_string(R"(<robot name="x"><link name="a"/><link name="b"/>
          <joint name="slider" type="planar"><parent link="a"/><child link="b"/></joint></robot>)",
                               "planar.urdf");
        FAIL() << "no error";
    } catch (const FormatError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "planar.urdf: joint 'slider' is planar: only revolute, continuous, prismatic and fixed joints are "
                  "supported inside the tree");
    }
    EXPECT_THROW((void)load_urdf_file("/nonexistent/robot.urdf"), FormatError);
    // Binary or truncated UTF-8 is refused before the XML parser sees it.
    try {
        (void)load_urdf_string("<robot name=\"x\"><link name=\"a\xda\"/></robot>\xda", "binary.urdf");
        FAIL() << "no error";
    } catch (const FormatError& e) {
        EXPECT_EQ(std::string(e.what()), "binary.urdf: not UTF-8 text (byte 29)");
    }
    EXPECT_NO_THROW((void)load_urdf_string("<robot name=\"r\xc3\xa9\"><link name=\"a\"/></robot>", "accent.urdf"));
    // Absurd numbers are refused rather than turned into inf/NaN kinematics.
    try {
        (void)load_urdf_string(R"(<robot name="x"><link name="a"/><link name="b"/>
          <joint name="j" type="fixed"><parent link="a"/><child link="b"/><origin xyz="1e300 0 0"/></joint></robot>)",
                               "huge.urdf");
        FAIL() << "no error";
    } catch (const FormatError& e) {
        EXPECT_EQ(std::string(e.what()), "huge.urdf: joint 'j' has a non-finite or huge <origin>");
    }
    EXPECT_THROW((void)load_urdf_string(R"(<robot name="x"><link name="a"><inertial><mass value="-1"/>
          <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>)",
                                        "negative.urdf"),
                 FormatError);
    const RobotModel m = load_urdf_string(kTwoLinkUrdf, "two.urdf");
    try {
        (void)m.frame_index("left_foot");
        FAIL() << "no error";
    } catch (const FormatError& e) {
        EXPECT_EQ(std::string(e.what()), "two.urdf: unknown frame 'left_foot'");
    }
    EXPECT_EQ(m.find_joint("elbow"), -1);
}

TEST(RobotModel, MujocoStyleWorldRootWithFloatingJointUsesTheChildAsBase) {
    const RobotModel m = load_urdf_string(R"(<robot name="x"><link name="world"/>
      <link name="pelvis"><inertial><mass value="5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
      <joint name="floating_base_joint" type="floating"><parent link="world"/><child link="pelvis"/></joint></robot>)",
                                          "world.urdf");
    EXPECT_EQ(m.bodies[0].name, "pelvis");
    EXPECT_EQ(m.num_joints(), 0);
    EXPECT_EQ(m.find_frame("world"), -1);
    EXPECT_DOUBLE_EQ(m.total_mass, 5.0);
}

// urdfdom keeps joints in name order; the model visits children in the file's order instead.
TEST(RobotModel, JointsFollowTheFileOrderNotTheNameOrder) {
    const std::string xml = R"(<?xml version="1.0"?>
<robot name="order">
  <!-- <joint name="a_commented" type="revolute"> is not a joint -->
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/>
  <joint type='revolute' name='zeta'><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="beta" type="continuous"><parent link="l1"/><child link="l2"/><axis xyz="0 1 0"/></joint>
  <joint name="alpha"
         type="prismatic"><parent link="base"/><child link="l3"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/></joint>
  <joint name="gamma" type="fixed"><parent link="base"/><child link="l4"/></joint>
  <transmission name="t"><joint name="alpha"/><actuator name="m"/></transmission>
</robot>)";
    EXPECT_EQ(joint_names_in_file_order(xml), (std::vector<std::string>{"zeta", "beta", "alpha", "gamma"}));
    const RobotModel m = load_urdf_string(xml, "order.urdf");
    ASSERT_EQ(m.num_joints(), 3);
    EXPECT_EQ(m.joints[0].name, "zeta");  // by name it would be alpha, beta, zeta
    EXPECT_EQ(m.joints[1].name, "beta");
    EXPECT_EQ(m.joints[2].name, "alpha");
    EXPECT_EQ(m.bodies[2].parent, 1);  // beta's body hangs from zeta's
    EXPECT_EQ(m.bodies[3].parent, 0);
}

TEST(RobotModel, G1JointsAreInItsFileOrder) {
    MIMIC_REQUIRE_FILE(path, test::data_file(kG1));
    const RobotModel m = load_urdf_file(path);
    const std::vector<std::string> in_file = joint_names_in_file_order(read_text(path));
    std::vector<std::string> actuated;
    for (const auto& name : in_file)
        if (m.find_joint(name) >= 0) actuated.push_back(name);
    std::vector<std::string> names;
    for (const auto& joint : m.joints) names.push_back(joint.name);
    EXPECT_EQ(names, actuated);
    EXPECT_EQ(names.front(), "left_hip_pitch_joint");
    EXPECT_EQ(names[12], "waist_yaw_joint");
}

}  // namespace
}  // namespace mimic::robot
