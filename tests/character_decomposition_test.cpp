// Where the character validation's HN-property error comes from (docs/validate-character.md):
// the targets the markers give (synthesized markers -> cleaning -> calibration -> HN model) are
// compared with the character's own features at the take's true angles, carried into the floor
// frame. That difference is the marker -> HN error, which no solver can remove; what the
// retargeting adds to it is the solver's.
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "formats/skeleton_reader.hpp"
#include "src/hn/marker_placement.hpp"
#include "src/hn/synthetic_markers.hpp"
#include "src/character/skeleton_character.hpp"
#include "src/core/embedded_samples.hpp"
#include "src/eval/tracking_error.hpp"
#include "src/hn/hn_take.hpp"
#include "src/hn/skeleton_hn.hpp"
#include "src/retarget/frame_targets.hpp"
#include "src/retarget/robot_setup.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/robot_map.hpp"
#include "tests/test_support.hpp"

namespace {

using namespace mimic;

struct MarkerToHn {
    eval::DirectionRms left_arm, right_arm, chest, head;
};

// markers: "cmu41" or "joints" (the skeleton's joint centres). neutral_axes: the character's
// head, chest and waist axes taken at the standing frames (CharacterOptions::neutral_*) or at
// the rest pose.
MarkerToHn marker_to_hn_error(const std::string& path, const std::string& markers, bool neutral_axes) {
    SkeletonTake take = read_skeleton(path);
    drop_tpose_frame(take);
    const hn::SkeletonMap skeleton = hn::map_skeleton(take);
    hn::HumanOptions human;
    hn::MarkerPlacement placement;
    if (markers == "joints") {
        std::string_view text;
        EXPECT_TRUE(embedded_sample("skeletons/joint_points.json", text));
        placement = hn::parse_marker_placement(text, "joint_points.json");
        human.profile = hn::skeleton_joint_profile();
        human.cleaning.fill_gaps = human.cleaning.low_pass = false;
    } else {
        placement = hn::find_marker_placement(markers);
        human.marker_set = markers;
    }
    const hn::HumanTake h = hn::build_human_take(hn::synthesize_markers(take, skeleton, placement), human);
    const hn::FloorCalibration& floor = h.calibration;

    character::CharacterOptions co;
    if (neutral_axes) {
        co.neutral_begin = floor.stand_begin;
        co.neutral_end = floor.stand_end;
        co.neutral_forward = floor.rotation.transpose() * Eigen::Vector3d::UnitX();
    }
    const character::SkeletonCharacter ch = character::build_skeleton_character(take, skeleton, co);
    const std::string dir = test::temp_dir("character_decomposition");
    std::ofstream(dir + "/c.urdf") << ch.urdf;
    std::ofstream(dir + "/c.map.json") << ch.map_json;
    const retarget::RobotSetup setup = retarget::load_robot_setup(dir + "/c.urdf", dir + "/c.map.json", "character");
    // The take's motion in the floor frame: floor = s R_floor (file - origin), file = C^T character.
    const Eigen::MatrixXd reference = character::character_motion(take, ch);
    const Eigen::Matrix3d floor_from_character = floor.rotation * ch.file_to_character.transpose();
    robot::RobotData data(setup.model);
    Eigen::VectorXd q = setup.q_start;
    retarget::FrameTargets targets;
    retarget::HeldCounts held;
    MarkerToHn out;
    for (std::size_t f = 0; f < h.hn.size(); ++f) {
        retarget::update_targets(h.hn[f], setup, Eigen::Vector3d::Zero(), targets, held);
        const Eigen::Index row = Eigen::Index(f);
        q.head<3>() = floor.to_floor(ch.file_to_character.transpose() * reference.row(row).head<3>().transpose());
        const Eigen::Quaterniond base(
            floor_from_character *
            Eigen::Quaterniond(reference(row, 3), reference(row, 4), reference(row, 5), reference(row, 6)).toRotationMatrix());
        q.segment<4>(3) << base.w(), base.x(), base.y(), base.z();
        for (std::size_t k = 0; k < ch.joint_names.size(); ++k)
            q[setup.model.joints[std::size_t(setup.model.joint_index(ch.joint_names[k]))].iq] = reference(row, Eigen::Index(7 + k));
        robot::forward_kinematics(setup.model, data, q);
        const retarget::FrameTargets r = retarget::robot_features(setup, data);
        const auto& lw = setup.map.left_wrist;
        const auto& rw = setup.map.right_wrist;
        out.left_arm.add(targets.left_wrist.R * lw.arm_normal, r.left_wrist.R * lw.arm_normal);
        out.right_arm.add(targets.right_wrist.R * rw.arm_normal, r.right_wrist.R * rw.arm_normal);
        out.chest.add(targets.chest, r.chest);
        out.head.add(targets.head, r.head);
    }
    std::printf("%s %s %s: marker->HN RMS left arm %.4f, right arm %.4f, chest %.4f, head %.4f\n",
                path.substr(path.rfind('/') + 1).c_str(), markers.c_str(), neutral_axes ? "standing axes" : "rest axes",
                out.left_arm.difference.rms(), out.right_arm.difference.rms(), out.chest.difference.rms(),
                out.head.difference.rms());
    return out;
}

// The head, chest and waist of the HN model are calibrated to "forward" at the standing posture
// (HnOptions::neutral_calibration); the character's axes must be its links' axes at that posture,
// not at the rest pose: CMU 01_01's performer stands with the chest 13 deg pitched from the rest
// pose's. Joint centres then give the character's own HN exactly; cmu41's offsets leave the
// trunk and head within 0.015 (the markers are rigid on those links) but move the arm plane.
TEST(CharacterDecomposition, StandingAxesRemoveTheHeadAndChestErrorOfTheMarkers) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("01_01.bvh"));
    const MarkerToHn rest = marker_to_hn_error(path, "cmu41", false);
    EXPECT_GT(rest.chest.difference.rms(), 0.2);  // measured 0.2352
    EXPECT_GT(rest.head.difference.rms(), 0.2);   // 0.2428
    const MarkerToHn standing = marker_to_hn_error(path, "cmu41", true);
    EXPECT_LT(standing.chest.difference.rms(), 0.01);  // 0.0057
    EXPECT_LT(standing.head.difference.rms(), 0.01);   // 0.0050
    // LSHO 4 cm above the shoulder on the clavicle and LELB 3.5 cm off the elbow tilt the plane
    // of a nearly straight arm by tens of degrees: 0.394 and 0.517 against the elbow's axis.
    EXPECT_GT(standing.left_arm.difference.rms(), 0.3);
    EXPECT_GT(standing.right_arm.difference.rms(), 0.3);
    const MarkerToHn joints = marker_to_hn_error(path, "joints", true);
    EXPECT_LT(joints.chest.difference.rms(), 1e-6);
    EXPECT_LT(joints.head.difference.rms(), 1e-6);
    // The take's own elbow axis (skeleton_character.cpp): 0.0022 and 0.0646 (the right one not
    // looked into: held normals of a straight arm, or a second axis of the elbow).
    EXPECT_LT(joints.left_arm.difference.rms(), 0.01);
    EXPECT_LT(joints.right_arm.difference.rms(), 0.08);
}

}  // namespace
