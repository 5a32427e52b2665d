// load_robot_setup's check of a map's arm-normal sign (align_arm_normal, src/retarget/robot_setup.cpp)
// on the characters of the character validation (docs/validate-character.md): their map's arm
// normal is the take's own elbow axis with the take's sign, so the check must keep it, and must
// reverse it when the map is given the other sign. The check measures the arm's bend from the
// shoulder (glenohumeral) joint; measured from the first body below the chest, the clavicle on
// these skeletons, it reversed 7 of the 8 arms of 01_01 and 01_03 (both characters) and none of
// Boxing_Toes: a verdict on the clavicle - shoulder - wrist plane, not on the elbow.
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "formats/skeleton_reader.hpp"
#include "src/hn/marker_placement.hpp"
#include "src/hn/synthetic_markers.hpp"
#include "src/character/skeleton_character.hpp"
#include "src/hn/hn_take.hpp"
#include "src/retarget/robot_setup.hpp"
#include "tests/test_support.hpp"

namespace {

using namespace mimic;

int reversal_notes(const retarget::RobotSetup& setup) {
    int n = 0;
    for (const auto& note : setup.notes) n += note.find("arm_normal of the map points against") != std::string::npos;
    return n;
}

// The characters of validate_character (original, and arms x0.8 / legs x1.2), standing in the
// take's standing posture, loaded with their own map and with its arm normals negated.
void check_take(const std::string& path) {
    SkeletonTake take = read_skeleton(path);
    drop_tpose_frame(take);
    if (take.frame_count() > 1500) take = skeleton_frames(take, 0, 1500);
    const hn::SkeletonMap skeleton = hn::map_skeleton(take);
    hn::HumanOptions human;
    human.marker_set = "cmu41";
    const hn::HumanTake h =
        hn::build_human_take(hn::synthesize_markers(take, skeleton, hn::find_marker_placement("cmu41")), human);
    for (const double arm_scale : {1.0, 0.8}) {
        character::CharacterOptions co;
        co.arm_scale = arm_scale;
        co.leg_scale = arm_scale == 1.0 ? 1.0 : 1.2;
        co.neutral_begin = h.calibration.stand_begin;
        co.neutral_end = h.calibration.stand_end;
        co.neutral_forward = h.calibration.rotation.transpose() * Eigen::Vector3d::UnitX();
        const character::SkeletonCharacter ch = character::build_skeleton_character(take, skeleton, co);
        const std::string dir = test::temp_dir("character_arm_normal");
        std::ofstream(dir + "/c.urdf") << ch.urdf;
        std::ofstream(dir + "/c.map.json") << ch.map_json;
        nlohmann::json flipped = nlohmann::json::parse(ch.map_json);
        for (const char* side : {"left_wrist", "right_wrist"})
            for (auto& v : flipped[side]["arm_normal"]) v = -v.get<double>();
        std::ofstream(dir + "/flipped.map.json") << flipped.dump(2);

        const retarget::RobotSetup own = retarget::load_robot_setup(dir + "/c.urdf", dir + "/c.map.json", "character");
        EXPECT_EQ(reversal_notes(own), 0) << path << " arm scale " << arm_scale;
        const retarget::RobotSetup other =
            retarget::load_robot_setup(dir + "/c.urdf", dir + "/flipped.map.json", "character");
        EXPECT_EQ(reversal_notes(other), 2) << path << " arm scale " << arm_scale;
        // Reversed back: the setups then use the same normals.
        EXPECT_LT((other.map.left_wrist.arm_normal - own.map.left_wrist.arm_normal).norm(), 1e-9);
        EXPECT_LT((other.map.right_wrist.arm_normal - own.map.right_wrist.arm_normal).norm(), 1e-9);
    }
}

TEST(CharacterArmNormal, TheTakesOwnElbowAxisKeepsItsSignOn01_01And01_03) {
    MIMIC_REQUIRE_FILE(a, test::debian_bvh("01_01.bvh"));
    MIMIC_REQUIRE_FILE(b, test::debian_bvh("01_03.bvh"));
    check_take(a);
    check_take(b);
}

TEST(CharacterArmNormal, TheTakesOwnElbowAxisKeepsItsSignOnBoxing) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("Boxing_Toes.bvh"));
    check_take(path);
}

}  // namespace
