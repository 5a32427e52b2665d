// The human side on real takes: marker-set choice, floor calibration and the HN model.
#include <cmath>
#include <filesystem>
#include <numbers>

#include <gtest/gtest.h>

#include "formats/capture_file.hpp"
#include "formats/format_error.hpp"
#include "src/hn/hn_take.hpp"
#include "test_support.hpp"

using namespace mimic;

namespace {

using TakeCase = test::SharedTake;
constexpr const auto& kTakes = test::kSharedMarkerTakes;

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

// Applies p -> R p + t to every visible sample (a rigid move of the whole lab).
MarkerTake moved(const MarkerTake& take, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
    MarkerTake out = take;
    for (std::size_t f = 0; f < out.frame_count(); ++f)
        for (std::size_t m = 0; m < out.marker_count(); ++m)
            if (out.visible(f, m)) out.at(f, m) = R * take.at(f, m) + t;
    return out;
}

}  // namespace

class HnOnRealTakes : public ::testing::TestWithParam<TakeCase> {};

TEST_P(HnOnRealTakes, ChoosesTheMarkerSetAndGivesFiniteUnitElements) {
    MIMIC_REQUIRE_FILE(path, test::data_file(GetParam().file));
    hn::HumanOptions options;
    options.calibration.target_height_m = 1.539;  // HRP-2
    const hn::HumanTake h = hn::build_human_take(read_marker_file(path), options);
    EXPECT_EQ(h.marker_set.profile.name, GetParam().marker_set);
    EXPECT_DOUBLE_EQ(h.marker_set_match, 1.0);
    ASSERT_EQ(h.hn.size(), h.markers.frame_count());
    EXPECT_NEAR(h.calibration.performer_height_m * h.calibration.scale, 1.539, 1e-12);

    std::size_t valid = 0;
    for (const hn::HnFrame& fr : h.hn) {
        for (std::size_t e = 0; e < hn::kHnElementCount; ++e) {
            const hn::HnElement el = hn::HnElement(e);
            ASSERT_TRUE(fr[el].allFinite()) << hn::hn_element_name(el);
            if (!fr.is_valid(el)) continue;
            ++valid;
            if (hn::hn_element_is_direction(el)) {
                EXPECT_NEAR(fr[el].norm(), 1.0, 1e-9) << hn::hn_element_name(el);
            }
        }
        EXPECT_EQ(fr[hn::HnElement::com].z(), 0.0);
    }
    // Nearly every element is seen in these takes (the gaps are short).
    EXPECT_GT(double(valid) / double(h.hn.size() * hn::kHnElementCount), 0.9);
}

TEST_P(HnOnRealTakes, StandingFramesLookForwardInTheFloorFrame) {
    MIMIC_REQUIRE_FILE(path, test::data_file(GetParam().file));
    const hn::HumanTake h = hn::build_human_take(read_marker_file(path));
    const hn::FloorCalibration& c = h.calibration;
    ASSERT_LT(c.stand_begin, c.stand_end);
    for (std::size_t f = c.stand_begin; f < c.stand_end; ++f) {
        const hn::HnFrame& fr = h.hn[f];
        if (fr.is_valid(hn::HnElement::head_forward)) {
            EXPECT_LT(angle_deg(fr[hn::HnElement::head_forward], Eigen::Vector3d::UnitX()), 10.0) << "frame " << f;
        }
        if (fr.is_valid(hn::HnElement::waist_forward)) {
            EXPECT_LT(angle_deg(fr[hn::HnElement::waist_forward], Eigen::Vector3d::UnitX()), 10.0) << "frame " << f;
        }
        if (!c.standing_found) continue;  // a walking start: the feet move in the stillest window
        // Feet: left on +y, right on -y, on the floor.
        EXPECT_GT(fr[hn::HnElement::left_foot].y(), 0.05);
        EXPECT_LT(fr[hn::HnElement::right_foot].y(), -0.05);
        EXPECT_LT(std::abs(fr[hn::HnElement::left_foot].z()), 0.15);
        if (c.feet_line_used) {
            // Feet side by side: the thesis's floor frame puts both on the y axis.
            EXPECT_LT(std::abs(fr[hn::HnElement::left_foot].x()), 0.02) << "frame " << f;
            EXPECT_LT(std::abs(fr[hn::HnElement::right_foot].x()), 0.02) << "frame " << f;
        }
    }
}

TEST_P(HnOnRealTakes, RigidlyMovedAndYUpCopiesGiveTheSameModel) {
    MIMIC_REQUIRE_FILE(path, test::data_file(GetParam().file));
    const MarkerTake take = read_marker_file(path);
    const hn::HumanTake reference = hn::build_human_take(take);

    // A yaw of 37 degrees and a shift; then the same take written Y-up: (x, y, z) -> (x, z, -y).
    const bool z_up = reference.calibration.up_axis == "+z";
    const Eigen::Vector3d up = z_up ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
    const Eigen::Matrix3d yaw = Eigen::AngleAxisd(37.0 * std::numbers::pi / 180.0, up).toRotationMatrix();
    Eigen::Matrix3d z_to_y;
    z_to_y << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    for (const Eigen::Matrix3d& R : {Eigen::Matrix3d(yaw), Eigen::Matrix3d(z_up ? z_to_y : z_to_y.transpose())}) {
        const hn::HumanTake copy = hn::build_human_take(moved(take, R, Eigen::Vector3d(1.25, -3.5, 0.75)));
        ASSERT_EQ(copy.hn.size(), reference.hn.size());
        EXPECT_EQ(copy.calibration.stand_begin, reference.calibration.stand_begin);
        double worst = 0.0;
        for (std::size_t f = 0; f < copy.hn.size(); ++f)
            for (std::size_t e = 0; e < hn::kHnElementCount; ++e) {
                ASSERT_EQ(copy.hn[f].is_valid(hn::HnElement(e)), reference.hn[f].is_valid(hn::HnElement(e)));
                worst = std::max(worst, (copy.hn[f].value[e] - reference.hn[f].value[e]).norm());
            }
        EXPECT_LT(worst, 1e-9);
    }
}

INSTANTIATE_TEST_SUITE_P(SharedTakes, HnOnRealTakes, ::testing::ValuesIn(kTakes),
                         [](const ::testing::TestParamInfo<TakeCase>& param_info) {
                             return test::test_name_of_file(param_info.param.file);
                         });

TEST(HnCleaning, FillsTheShortGapsOfCmuAndMarksThem) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    const MarkerTake raw = read_marker_file(path);
    const int rshn = raw.find("RSHN");
    ASSERT_GE(rshn, 0);
    ASSERT_FALSE(raw.visible(0, std::size_t(rshn)));  // RSHN is missing in frames 0-2 (c3d_reader_test)
    const hn::HumanTake h = hn::build_human_take(raw);
    for (std::size_t f = 0; f < 3; ++f) {
        EXPECT_TRUE(h.markers.visible(f, std::size_t(rshn)));
        EXPECT_TRUE(h.markers.filled(f, std::size_t(rshn)));
    }
    EXPECT_FALSE(h.markers.filled(3, std::size_t(rshn)));
    EXPECT_NE(h.notes[1].find("cleaning: 3 missing samples filled"), std::string::npos) << h.notes[1];
}

TEST(HnCleaning, RebuildsALongGapFromTheSegmentMatesAndMarksIt) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    const MarkerTake truth = read_marker_file(path);
    MarkerTake cut = truth;
    const std::size_t lfhd = std::size_t(cut.find("LFHD"));
    for (std::size_t f = 600; f < 720; ++f) cut.set_missing(f, lfhd);  // 1 s; RFHD, LBHD, RBHD stay seen
    hn::HumanOptions rigid;  // compare the filled samples themselves: no low-pass
    rigid.cleaning.low_pass = false;
    hn::HumanOptions smoother_only = rigid;
    smoother_only.cleaning.rigid_fill = false;
    const hn::HumanTake h = hn::build_human_take(cut, rigid), s = hn::build_human_take(cut, smoother_only);
    // The 120 LFHD samples and RSHN's own 3 missing frames at the start of the take: every gap with
    // three measured mates goes to the segment, the short ones too.
    EXPECT_NE(h.notes[1].find("cleaning: 123 missing samples filled (123 from rigid segments, 0 by the RTS smoother"),
              std::string::npos) << h.notes[1];
    EXPECT_NE(s.notes[1].find("cleaning: 123 missing samples filled (0 from rigid segments, 123 by the RTS smoother"),
              std::string::npos) << s.notes[1];
    // Errors in the lab frame: undo the calibration of the filled samples.
    auto error = [&](const hn::HumanTake& t, double& rms) {
        const hn::FloorCalibration& c = t.calibration;
        double worst = 0.0, sum2 = 0.0;
        for (std::size_t f = 600; f < 720; ++f) {
            EXPECT_TRUE(t.markers.filled(f, lfhd));
            const Eigen::Vector3d lab = c.rotation.transpose() * (t.markers.at(f, lfhd) / c.scale) + c.origin;
            const double e = (lab - truth.at(f, lfhd)).norm();
            worst = std::max(worst, e), sum2 += e * e;
        }
        rms = std::sqrt(sum2 / 120.0);
        return worst;
    };
    double rigid_rms = 0.0, smoother_rms = 0.0;
    const double rigid_worst = error(h, rigid_rms), smoother_worst = error(s, smoother_rms);
    EXPECT_FALSE(h.markers.filled(599, lfhd));
    std::printf("LFHD 1 s gap: rigid %.2f mm rms %.2f worst, RTS alone %.2f rms %.2f worst\n", rigid_rms * 1e3,
                rigid_worst * 1e3, smoother_rms * 1e3, smoother_worst * 1e3);
    EXPECT_LT(rigid_rms, 0.5 * smoother_rms);
    EXPECT_LT(rigid_worst, smoother_worst);
}

TEST(HnStraightArm, NormalStaysFiniteUnitAndContinuous) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/pig_static_trial.c3d"));
    MarkerTake take = read_marker_file(path);
    const int sho = take.find("LSHO"), elb = take.find("LELB"), wra = take.find("LWRA"), wrb = take.find("LWRB");
    ASSERT_GE(sho, 0);
    // Frames 100..299: the wrist swings through the straight-arm line and back; at frame 200 the
    // shoulder, elbow and wrist are exactly collinear.
    for (std::size_t f = 100; f < 300; ++f) {
        const Eigen::Vector3d s = take.at(f, std::size_t(sho)), e = take.at(f, std::size_t(elb));
        Eigen::Vector3d side = (e - s).cross(Eigen::Vector3d::UnitZ()).normalized();
        const double bend = 0.002 * (double(f) - 200.0);  // metres off the line
        const Eigen::Vector3d w = e + (e - s).normalized() * 0.25 + side * bend;
        take.at(f, std::size_t(wra)) = w;
        take.at(f, std::size_t(wrb)) = w;
    }
    hn::HumanOptions raw;  // the HN step itself: no low-pass smearing the synthetic segment's edges
    raw.cleaning.fill_gaps = false;
    raw.cleaning.low_pass = false;
    const hn::HumanTake h = hn::build_human_take(take, raw);
    double worst_jump = 0.0;
    std::size_t held = 0;
    for (std::size_t f = 100; f < 300; ++f) {
        const hn::HnFrame& fr = h.hn[f];
        ASSERT_TRUE(fr.is_valid(hn::HnElement::left_arm_normal)) << f;
        ASSERT_NEAR(fr[hn::HnElement::left_arm_normal].norm(), 1.0, 1e-9);
        held += fr.is_held(hn::HnElement::left_arm_normal);
        if (f > 100)
            worst_jump = std::max(worst_jump, angle_deg(fr[hn::HnElement::left_arm_normal], h.hn[f - 1][hn::HnElement::left_arm_normal]));
    }
    EXPECT_GT(held, 0u);
    // Through the line the measured normal would reverse (the arm "bends the other way" by a few
    // millimetres); the HN normal keeps its sign and turns by at most a few degrees a frame.
    EXPECT_LT(worst_jump, 5.0);
    EXPECT_GT(h.hn[299][hn::HnElement::left_arm_normal].dot(h.hn[100][hn::HnElement::left_arm_normal]), 0.9);
}

TEST(HnErrors, TakeWithoutArmAndHeadMarkersIsRefusedWithWhatIsMissing) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/opensim_blanks_for_missing.trc"));
    try {
        hn::build_human_take(read_marker_file(path));
        FAIL() << "expected a FormatError";
    } catch (const FormatError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("opensim_blanks_for_missing.trc"), std::string::npos);
        EXPECT_NE(msg.find("left_arm_normal"), std::string::npos) << msg;
        EXPECT_NE(msg.find("LELB"), std::string::npos) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos);
    }
}

TEST(HnErrors, LyingPerformerIsRefused) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/pig_static_trial.c3d"));
    Eigen::Matrix3d lie;  // z -> x: the performer lies along the lab's x axis
    lie << 0, 0, 1, 0, 1, 0, -1, 0, 0;
    try {
        hn::build_human_take(moved(read_marker_file(path), lie, Eigen::Vector3d::Zero()));
        FAIL() << "expected a FormatError";
    } catch (const FormatError& e) {
        EXPECT_NE(std::string(e.what()).find("not upright"), std::string::npos) << e.what();
    }
}

TEST(MarkerSetProfiles, BadProfilesNameTheKey) {
    auto message = [](const std::string& text) {
        try {
            hn::parse_marker_set(text, "lab.json");
        } catch (const FormatError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message("{"), message("{")) ;
    EXPECT_NE(message("{").find("lab.json: not valid JSON"), std::string::npos);
    EXPECT_NE(message(R"({"landmarks": {}})").find("key 'name'"), std::string::npos);
    EXPECT_NE(message(R"({"name": "x", "landmarks": {"head_centre": "LFHD"}})").find("key 'landmarks.head_centre'"),
              std::string::npos);
    EXPECT_NE(message(R"({"name": "x", "landmarks": {"a": [["A"]]}, "elements": {"nose": {"position": "a"}}})")
                  .find("key 'elements.nose'"),
              std::string::npos);
    // A profile that leaves the default rules pointing at undefined landmarks.
    EXPECT_NE(message(R"({"name": "x", "landmarks": {"a": [["A"]]}})").find("which 'landmarks' does not define"),
              std::string::npos);
}

TEST(MarkerSetProfiles, BuiltInsLoadAndRankByLabels) {
    const auto& sets = hn::builtin_marker_sets();
    ASSERT_EQ(sets.size(), 3u);
    const auto ranked = hn::rank_marker_sets({"LFHD", "RFHD", "LBHD", "RBHD", "LFWT", "RFWT", "LBWT", "RBWT"}, sets);
    EXPECT_EQ(ranked.front().profile->name, "cmu41");
    EXPECT_THROW(hn::find_marker_set("no_such_set"), FormatError);
}
