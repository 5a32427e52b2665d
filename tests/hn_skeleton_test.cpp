// The HN model of a skeleton take from its joint centres, on Debian's BVH takes (CMU 01_01 and
// 01_03, and Boxing_Toes, whose joints are named differently and are mapped by the guess).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "formats/format_error.hpp"
#include "formats/skeleton_reader.hpp"
#include "src/hn/synthetic_markers.hpp"
#include "src/hn/skeleton_hn.hpp"
#include "test_support.hpp"

using namespace mimic;

namespace {

struct BvhCase {
    const char* file;
    const char* map;
    bool starts_standing;  // 01_03 walks from the first frame: no still window in the first 3 s
};

const BvhCase kBvh[] = {{"01_01.bvh", "cmu_bvh", true}, {"01_03.bvh", "cmu_bvh", false}, {"Boxing_Toes.bvh", "guessed", true}};

bool has_note(const hn::HumanTake& h, const std::string& text) {
    for (const auto& n : h.notes)
        if (n.find(text) != std::string::npos) return true;
    return false;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

// The whole take moved rigidly: the root's motion is composed with p -> R p + t.
SkeletonTake moved(const SkeletonTake& take, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
    SkeletonTake out = take;
    const Eigen::Quaterniond q(R);
    for (std::size_t f = 0; f < out.frame_count(); ++f)
        out.set_local(f, 0, R * take.translation(f, 0) + t, q * take.rotation(f, 0));
    return out;
}

std::string case_name(const ::testing::TestParamInfo<BvhCase>& info) {
    std::string n = info.param.file;
    n = n.substr(0, n.find('.'));
    for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return n;
}

}  // namespace

class SkeletonHn : public ::testing::TestWithParam<BvhCase> {};

TEST_P(SkeletonHn, MapsTheJointsAndGivesFiniteUnitElementsEveryFrame) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh(GetParam().file));
    SkeletonTake take = read_skeleton(path);
    const std::size_t frames = take.frame_count() - (take.tpose_first_frame ? 1 : 0);
    const hn::HumanTake h = hn::skeleton_human_take(take);
    EXPECT_TRUE(has_note(h, std::string("skeleton map ") + GetParam().map)) << h.notes[1];
    EXPECT_EQ(has_note(h, "dropped the leading T-pose frame"), take.tpose_first_frame);
    ASSERT_EQ(h.hn.size(), frames);
    for (const hn::HnFrame& fr : h.hn) {
        for (std::size_t e = 0; e < hn::kHnElementCount; ++e) {
            const hn::HnElement el = hn::HnElement(e);
            ASSERT_TRUE(fr.is_valid(el)) << hn::hn_element_name(el);  // joints are never missing
            ASSERT_TRUE(fr[el].allFinite()) << hn::hn_element_name(el);
            if (hn::hn_element_is_direction(el)) {
                ASSERT_NEAR(fr[el].norm(), 1.0, 1e-9) << hn::hn_element_name(el);
            }
        }
        EXPECT_EQ(fr[hn::HnElement::com].z(), 0.0);
    }
    // BVH is Y-up; the floor frame is z up, and the performer (scale 1) is an adult.
    EXPECT_EQ(h.calibration.up_axis, "+y");
    EXPECT_GT(h.calibration.performer_height_m, 1.4);
    EXPECT_LT(h.calibration.performer_height_m, 2.0);
}

TEST_P(SkeletonHn, StandingFramesLookForwardWithTheFeetOnTheYAxis) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh(GetParam().file));
    const SkeletonTake take = read_skeleton(path);
    hn::SkeletonHnOptions anatomical;  // the joints' own directions, no standing-posture offset removed
    anatomical.hn.neutral_calibration = false;
    for (const hn::SkeletonHnOptions& options : {hn::SkeletonHnOptions{}, anatomical}) {
        const hn::HumanTake h = hn::skeleton_human_take(take, options);
        const hn::FloorCalibration& c = h.calibration;
        ASSERT_EQ(c.standing_found, GetParam().starts_standing);
        if (!c.standing_found) continue;
        ASSERT_LT(c.stand_begin, c.stand_end);
        double worst_head = 0.0, worst_waist = 0.0, worst_feet_x = 0.0;
        for (std::size_t f = c.stand_begin; f < c.stand_end; ++f) {
            const hn::HnFrame& fr = h.hn[f];
            worst_head = std::max(worst_head, angle_deg(fr[hn::HnElement::head_forward], Eigen::Vector3d::UnitX()));
            worst_waist = std::max(worst_waist, angle_deg(fr[hn::HnElement::waist_forward], Eigen::Vector3d::UnitX()));
            EXPECT_GT(fr[hn::HnElement::left_foot].y(), 0.05);
            EXPECT_LT(fr[hn::HnElement::right_foot].y(), -0.05);
            EXPECT_LT(std::abs(fr[hn::HnElement::left_foot].z()), 0.05);  // foot centroids 2-4 cm above the floor
            worst_feet_x = std::max({worst_feet_x, std::abs(fr[hn::HnElement::left_foot].x()), std::abs(fr[hn::HnElement::right_foot].x())});
        }
        std::printf("%s (%s): standing frames %zu-%zu: head %.2f deg, waist %.2f deg from +x, feet |x| <= %.4f m\n",
                    GetParam().file, options.hn.neutral_calibration ? "standing posture = forward" : "anatomical",
                    c.stand_begin, c.stand_end, worst_head, worst_waist, worst_feet_x);
        ASSERT_TRUE(c.feet_line_used);
        EXPECT_LT(worst_feet_x, 0.02);
        // The pelvis's anatomical forward (rest pose) is within 10 degrees of the floor's +x, which
        // comes from the feet alone: 4.1 deg on 01_01, 1.2 deg on Boxing_Toes.
        EXPECT_LT(worst_waist, 10.0);
        // The head is bowed and turned by up to 17 deg (01_01) and 19 deg (Boxing_Toes) while
        // standing; with the standing posture as forward it is within 10 deg through the window.
        if (options.hn.neutral_calibration) EXPECT_LT(worst_head, 10.0);
        else EXPECT_LT(worst_head, 25.0);
    }
}

TEST_P(SkeletonHn, RotatedAndZUpCopiesGiveTheSameModel) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh(GetParam().file));
    const SkeletonTake take = read_skeleton(path);
    const hn::HumanTake reference = hn::skeleton_human_take(take);
    const Eigen::Matrix3d yaw = Eigen::AngleAxisd(37.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Matrix3d y_to_z = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
    for (const Eigen::Matrix3d& R : {yaw, Eigen::Matrix3d(y_to_z * yaw)}) {
        const hn::HumanTake copy = hn::skeleton_human_take(moved(take, R, Eigen::Vector3d(1.25, -3.5, 0.75)));
        ASSERT_EQ(copy.hn.size(), reference.hn.size());
        EXPECT_EQ(copy.calibration.stand_begin, reference.calibration.stand_begin);
        double worst = 0.0;
        for (std::size_t f = 0; f < copy.hn.size(); ++f)
            for (std::size_t e = 0; e < hn::kHnElementCount; ++e)
                worst = std::max(worst, (copy.hn[f].value[e] - reference.hn[f].value[e]).norm());
        EXPECT_LT(worst, 1e-9);
    }
}

// The same takes through markers: cmu41 and Plug-in Gait markers synthesized on the skeleton (with
// 0.5 mm noise), then the whole marker pipeline (choice of the set from the labels, cleaning,
// calibration, HN).
TEST_P(SkeletonHn, SynthesizedMarkersGiveFiniteUnitElementsEveryFrame) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh(GetParam().file));
    SkeletonTake take = read_skeleton(path);
    drop_tpose_frame(take);
    const hn::SkeletonMap map = hn::map_skeleton(take);
    hn::SynthOptions noisy;
    noisy.noise_mm = 0.5;
    for (const char* set : {"cmu41", "plug_in_gait"}) {
        const hn::HumanTake h = hn::build_human_take(hn::synthesize_markers(take, map, hn::find_marker_placement(set), noisy));
        EXPECT_EQ(h.marker_set.profile.name, set);
        EXPECT_DOUBLE_EQ(h.marker_set_match, 1.0);
        ASSERT_EQ(h.hn.size(), take.frame_count());
        std::size_t held = 0;
        for (const hn::HnFrame& fr : h.hn) {
            for (std::size_t e = 0; e < hn::kHnElementCount; ++e) {
                const hn::HnElement el = hn::HnElement(e);
                ASSERT_TRUE(fr.is_valid(el)) << set << " " << hn::hn_element_name(el);
                ASSERT_TRUE(fr[el].allFinite()) << set << " " << hn::hn_element_name(el);
                if (hn::hn_element_is_direction(el)) {
                    ASSERT_NEAR(fr[el].norm(), 1.0, 1e-9) << set << " " << hn::hn_element_name(el);
                }
            }
            held += fr.is_held(hn::HnElement::left_arm_normal) + fr.is_held(hn::HnElement::right_arm_normal);
        }
        EXPECT_EQ(h.calibration.up_axis, "+y");
        EXPECT_EQ(h.calibration.standing_found, GetParam().starts_standing) << set;
        for (std::size_t f = h.calibration.stand_begin; h.calibration.standing_found && f < h.calibration.stand_end; ++f) {
            EXPECT_LT(angle_deg(h.hn[f][hn::HnElement::head_forward], Eigen::Vector3d::UnitX()), 10.0) << set << " " << f;
            EXPECT_LT(angle_deg(h.hn[f][hn::HnElement::waist_forward], Eigen::Vector3d::UnitX()), 10.0) << set << " " << f;
        }
        std::printf("%s, %s markers: %zu frames, arm normals held in %zu\n", GetParam().file, set, h.hn.size(), held);
    }
}

INSTANTIATE_TEST_SUITE_P(DebianBvh, SkeletonHn, ::testing::ValuesIn(kBvh), case_name);

TEST(SkeletonMap, GuessFindsBoxingTheArmsFromTheElbowsAndTheChestWhereTheyMeet) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("Boxing_Toes.bvh"));
    const SkeletonTake take = read_skeleton(path);
    const hn::SkeletonMap m = hn::map_skeleton(take);
    EXPECT_EQ(m.name, "guessed");
    auto name = [&](hn::SkeletonRole r) { return take.joint(std::size_t(m[r])).name; };
    EXPECT_EQ(name(hn::SkeletonRole::left_shoulder), "LeftShoulder");  // Boxing's LeftCollar is the clavicle
    EXPECT_EQ(name(hn::SkeletonRole::right_elbow), "RightElbow");
    EXPECT_EQ(name(hn::SkeletonRole::left_wrist), "LeftWrist");
    EXPECT_EQ(name(hn::SkeletonRole::chest), "Chest");
    EXPECT_EQ(name(hn::SkeletonRole::pelvis), "Hips");
    EXPECT_EQ(name(hn::SkeletonRole::left_knee), "LeftKnee");
    EXPECT_EQ(name(hn::SkeletonRole::right_toe), "RightToes");
    EXPECT_EQ(name(hn::SkeletonRole::neck), "Neck");
    EXPECT_GE(m.head_top, 0);
    // The rest pose faces +z (BVH convention), left +x, up +y.
    EXPECT_LT((m.rest_axes.col(0) - Eigen::Vector3d::UnitZ()).norm(), 1e-9);
    EXPECT_LT((m.rest_axes.col(1) - Eigen::Vector3d::UnitX()).norm(), 1e-9);
}

TEST(SkeletonMap, CmuGuessAgreesWithTheCmuProfile) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("01_01.bvh"));
    const SkeletonTake take = read_skeleton(path);
    const hn::SkeletonMap profile = hn::map_skeleton(take), guess = hn::guess_skeleton_map(take);
    EXPECT_EQ(profile.name, "cmu_bvh");
    for (std::size_t r = 0; r < hn::kSkeletonRoleCount; ++r) {
        if (hn::SkeletonRole(r) == hn::SkeletonRole::neck) continue;  // guess: Head's parent Neck1, as the profile
        EXPECT_EQ(profile.joint[r], guess.joint[r]) << hn::skeleton_role_name(hn::SkeletonRole(r));
    }
}

TEST(SkeletonMap, MissingJointsAndBadProfilesAreRefusedInOneLine) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("Boxing_Toes.bvh"));
    const SkeletonTake take = read_skeleton(path);
    try {
        hn::map_skeleton(take, "cmu_bvh");
        FAIL() << "expected a FormatError";
    } catch (const FormatError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("Boxing_Toes.bvh"), std::string::npos) << msg;
        EXPECT_NE(msg.find("LeftUpLeg"), std::string::npos) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos);
    }
    EXPECT_THROW(hn::parse_skeleton_profile(R"({"name": "x", "joints": {"pelvis": "Hips"}})", "x.json"), FormatError);
    EXPECT_THROW(hn::parse_skeleton_profile(R"({"name": "x", "joints": {"tail": "Hips"}})", "x.json"), FormatError);
    EXPECT_THROW(hn::parse_skeleton_profile("[1, 2", "x.json"), FormatError);
}
