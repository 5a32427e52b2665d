// The character of the thesis's chapter 3: a URDF built from a skeleton take must move exactly
// like the take when driven by the take's own angles, so a retargeting onto it can be scored
// against known joint angles.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "formats/format_error.hpp"
#include "formats/skeleton_reader.hpp"
#include "src/character/character_validation.hpp"
#include "src/character/skeleton_character.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/robot_data.hpp"
#include "src/robot/robot_map.hpp"
#include "src/robot/robot_model.hpp"
#include "src/robot/urdf_summary.hpp"
#include "tests/test_support.hpp"

namespace {

using mimic::character::build_skeleton_character;
using mimic::character::character_motion;
using mimic::character::CharacterOptions;
using mimic::character::SkeletonCharacter;

// The character's configuration vector for frame `row` of `motion` (columns in joint_names order).
Eigen::VectorXd to_model_q(const mimic::robot::RobotModel& model, const SkeletonCharacter& ch,
                           const Eigen::MatrixXd& motion, Eigen::Index row) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq);
    q.head<7>() = motion.row(row).head<7>().transpose();
    for (std::size_t k = 0; k < ch.joint_names.size(); ++k)
        q[model.joints[std::size_t(model.joint_index(ch.joint_names[k]))].iq] = motion(row, Eigen::Index(7 + k));
    return q;
}

// Worst distance between the character's link origins under its reference motion and the take's
// own joint positions (turned into the character axes), over every `stride`-th frame.
double worst_joint_position_error(const mimic::SkeletonTake& take, const SkeletonCharacter& ch, int stride) {
    const mimic::robot::RobotModel model = mimic::robot::load_urdf_string(ch.urdf, "character.urdf");
    mimic::robot::RobotData data(model);
    const Eigen::MatrixXd motion = character_motion(take, ch);
    double worst = 0.0;
    for (std::size_t f = 0; f < take.frame_count(); f += std::size_t(stride)) {
        mimic::robot::forward_kinematics(model, data, to_model_q(model, ch, motion, Eigen::Index(f)));
        const mimic::SkeletonPose pose = take.world_pose(f);
        for (std::size_t j = 0; j < take.joint_count(); ++j) {
            if (take.joint(j).end_site) continue;
            const Eigen::Vector3d expected = ch.file_to_character * pose.positions[j];
            const Eigen::Vector3d got = data.oMf[std::size_t(model.frame_index(take.joint(j).name))].p;
            worst = std::max(worst, (got - expected).norm());
        }
    }
    return worst;
}

TEST(SkeletonCharacter, DrivenByTheTakesAnglesTheCharacterMovesLikeTheTake) {
    for (const char* name : {"01_01.bvh", "Boxing_Toes.bvh"}) {
        MIMIC_REQUIRE_FILE(path, mimic::test::debian_bvh(name));
        mimic::SkeletonTake take = mimic::read_skeleton(path);
        mimic::drop_tpose_frame(take);
        const SkeletonCharacter ch = build_skeleton_character(take);
        // Every joint position at every 10th frame, within float precision of assimp's quaternions
        // turned through the Euler decomposition (asin loses digits near +-90 deg).
        EXPECT_LT(worst_joint_position_error(take, ch, 10), 1e-6) << name;
    }
}

TEST(SkeletonCharacter, CmuCharacterIsAStandingAdultWithAValidMap) {
    MIMIC_REQUIRE_FILE(path, mimic::test::debian_bvh("01_01.bvh"));
    mimic::SkeletonTake take = mimic::read_skeleton(path);
    mimic::drop_tpose_frame(take);
    const SkeletonCharacter ch = build_skeleton_character(take);
    // 30 skeleton joints with channels below the root x 3 rotations.
    EXPECT_EQ(ch.joint_names.size(), 90U);
    // Sole to the head's end site of CMU subject 01's skeleton at 0.0564 m per unit: 1.4605 m
    // (legs 0.10 + 0.40 + 0.42 m below the hips, spine and neck 0.53 m above).
    EXPECT_NEAR(ch.height_m, 1.4605, 5e-4);
    const mimic::robot::RobotModel model = mimic::robot::load_urdf_string(ch.urdf, "character.urdf");
    EXPECT_NEAR(model.total_mass, 70.0, 1e-6);
    EXPECT_EQ(model.num_joints(), 90);
    // The map reads and checks against the URDF's names.
    const mimic::robot::RobotMap map = mimic::robot::parse_robot_map(nlohmann::json::parse(ch.map_json), "character.map.json");
    EXPECT_NO_THROW(mimic::robot::check_robot_map(map, mimic::robot::parse_urdf_summary(ch.urdf, "character.urdf")));
    // The wrist element rides the forearm; its point is the wrist joint, one forearm length on.
    EXPECT_EQ(map.left_wrist.link, "LeftForeArm");
    EXPECT_NEAR(map.left_wrist.offset.norm(), 0.1966, 1e-3);
    // Without the standing frames the arm normal is still the take's own elbow axis (a
    // one-axis elbow in CMU's skeleton), 29 deg from the rest pose's "flexed forward" -z.
    EXPECT_NEAR(map.left_wrist.arm_normal.z(), -0.878, 2e-3);
    EXPECT_EQ(map.right_foot.link, "RightFoot");
    // Wrist axes are unit and perpendicular (the wrist task needs a rotation).
    EXPECT_NEAR(map.left_wrist.forearm.norm(), 1.0, 1e-12);
    EXPECT_NEAR(map.left_wrist.forearm.dot(map.left_wrist.arm_normal), 0.0, 1e-12);
    // T-pose: the left forearm points left (+y), the right one right.
    EXPECT_GT(map.left_wrist.forearm.y(), 0.9);
    EXPECT_LT(map.right_wrist.forearm.y(), -0.9);
    // The sole lies under the ankle.
    EXPECT_LT(map.left_foot.sole.offset.z(), -0.03);
}

TEST(SkeletonCharacter, LimbScalingChangesOnlyTheLimbs) {
    MIMIC_REQUIRE_FILE(path, mimic::test::debian_bvh("01_01.bvh"));
    mimic::SkeletonTake take = mimic::read_skeleton(path);
    mimic::drop_tpose_frame(take);
    const SkeletonCharacter plain = build_skeleton_character(take);
    CharacterOptions scaled_options;
    scaled_options.arm_scale = 0.8;
    scaled_options.leg_scale = 1.2;
    const SkeletonCharacter scaled = build_skeleton_character(take, scaled_options);
    auto rest_distance = [](const SkeletonCharacter& ch, const char* a, const char* b) {
        const mimic::robot::RobotModel model = mimic::robot::load_urdf_string(ch.urdf, "c.urdf");
        mimic::robot::RobotData data(model);
        Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq);
        q[3] = 1.0;
        mimic::robot::forward_kinematics(model, data, q);
        return (data.oMf[std::size_t(model.frame_index(a))].p - data.oMf[std::size_t(model.frame_index(b))].p).norm();
    };
    EXPECT_NEAR(rest_distance(scaled, "LeftArm", "LeftForeArm") / rest_distance(plain, "LeftArm", "LeftForeArm"), 0.8, 1e-9);
    EXPECT_NEAR(rest_distance(scaled, "RightForeArm", "RightHand") / rest_distance(plain, "RightForeArm", "RightHand"), 0.8, 1e-9);
    EXPECT_NEAR(rest_distance(scaled, "LeftUpLeg", "LeftLeg") / rest_distance(plain, "LeftUpLeg", "LeftLeg"), 1.2, 1e-9);
    EXPECT_NEAR(rest_distance(scaled, "Hips", "Head") / rest_distance(plain, "Hips", "Head"), 1.0, 1e-12);
    // Longer legs make a taller character.
    EXPECT_GT(scaled.height_m, plain.height_m + 0.1);
}

TEST(SkeletonCharacter, TaitBryanAnglesRecomposeForEveryOrder) {
    const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    const Eigen::Vector3d t(0.7, -1.2, 2.5);
    for (const auto& o : orders) {
        const Eigen::Matrix3d R = (Eigen::AngleAxisd(t[0], Eigen::Vector3d::Unit(o[0])) *
                                   Eigen::AngleAxisd(t[1], Eigen::Vector3d::Unit(o[1])) *
                                   Eigen::AngleAxisd(t[2], Eigen::Vector3d::Unit(o[2])))
                                      .toRotationMatrix();
        const Eigen::Vector3d a = mimic::character::tait_bryan_angles(R, o[0], o[1], o[2]);
        EXPECT_LT((a - t).norm(), 1e-12) << o[0] << o[1] << o[2];
    }
}

TEST(SkeletonCharacter, ASkeletonWithoutHandsIsRefusedNamingTheJoint) {
    const std::string bvh =
        "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
        " JOINT Spine1\n {\n  OFFSET 0 10 0\n  CHANNELS 3 Zrotation Yrotation Xrotation\n"
        "  JOINT Head\n  {\n   OFFSET 0 10 0\n   CHANNELS 3 Zrotation Yrotation Xrotation\n"
        "   End Site\n   {\n    OFFSET 0 5 0\n   }\n  }\n }\n}\n"
        "MOTION\nFrames: 1\nFrame Time: 0.01\n0 0 0 0 0 0 0 0 0 0 0 0\n";
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(bvh.data());
    const mimic::SkeletonTake take = mimic::read_skeleton_bytes({bytes, bvh.size()}, "bvh", "handless.bvh");
    try {
        build_skeleton_character(take);
        FAIL() << "a skeleton without hands cannot be a character";
    } catch (const mimic::FormatError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("handless.bvh"), std::string::npos) << what;
        EXPECT_NE(what.find("wrist"), std::string::npos) << what;
    }
}

}  // namespace

namespace {

// Table 3.2's comparison: the take's own motion scores zero; a joint off by 5 deg scores 5 deg,
// and a constant yaw and shift of the whole take (another floor frame) is removed.
TEST(CharacterValidation, JointRmsOfTheTakesOwnMotionIsZeroAndAnOffsetShows) {
    MIMIC_REQUIRE_FILE(path, mimic::test::debian_bvh("01_01.bvh"));
    mimic::SkeletonTake take = mimic::read_skeleton(path);
    mimic::drop_tpose_frame(take);
    const SkeletonCharacter ch = build_skeleton_character(take);
    const Eigen::MatrixXd reference = character_motion(take, ch);
    mimic::RobotMotion solved;
    solved.joint_names = ch.joint_names;
    solved.rate_hz = take.rate_hz();
    solved.q = reference.transpose();
    solved.times.assign(std::size_t(reference.rows()), 0.0);
    // Another floor frame: turned 30 deg about z and shifted.
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(0.5235987755982988, Eigen::Vector3d::UnitZ()));
    for (Eigen::Index f = 0; f < solved.q.cols(); ++f) {
        solved.q.col(f).head<3>() = turn * Eigen::Vector3d(solved.q.col(f).head<3>()) + Eigen::Vector3d(0.4, -0.2, 0.01);
        const Eigen::Quaterniond r = turn * Eigen::Quaterniond(solved.q(3, f), solved.q(4, f), solved.q(5, f), solved.q(6, f));
        solved.q.col(f).segment<4>(3) << r.w(), r.x(), r.y(), r.z();
    }
    const std::size_t elbow = std::size_t(std::find(ch.joint_names.begin(), ch.joint_names.end(), "LeftForeArm_y") - ch.joint_names.begin());
    ASSERT_LT(elbow, ch.joint_names.size());
    solved.q.row(Eigen::Index(7 + elbow)).array() += 5.0 * std::numbers::pi / 180.0;

    const mimic::character::JointComparison c = mimic::character::compare_with_reference(ch, reference, solved);
    EXPECT_EQ(c.frames, int(take.frame_count()));
    EXPECT_NEAR(c.alignment_yaw_deg, 30.0, 1e-6);
    for (double v : c.waist_position_rms_m) EXPECT_LT(v, 1e-9);
    for (double v : c.waist_rpy_rms_deg) EXPECT_LT(v, 1e-6);
    for (const auto& [name, rms] : c.joint_rms_deg) EXPECT_NEAR(rms, name == "LeftForeArm_y" ? 5.0 : 0.0, 1e-9) << name;
    EXPECT_EQ(c.left_arm_rms_deg.size(), 9U);  // LeftArm, LeftForeArm, LeftHand x 3 rotations
}

}  // namespace
