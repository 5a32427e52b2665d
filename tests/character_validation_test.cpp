// The character validation of the thesis's chapter 3 end to end (docs/validate-character.md):
// markers synthesized on a take, retargeted onto the take's own skeleton made a URDF character
// and onto a copy with arms x0.8 and legs x1.2, scored against the thesis's table 3.3. The
// project's target is half of the thesis's figures (issue 5): arm normals 0.05, chest 0.055,
// head 0.14.
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "src/character/character_validation.hpp"
#include "tests/test_support.hpp"

// Under AddressSanitizer (gcc's __SANITIZE_ADDRESS__, clang's __has_feature) the solve runs about
// 8x slower: the two tests took 122 s and 144 s there, most of CI's 10 minutes. Sanitized builds
// run fewer frames that still hold what each test is about (01_01's standing and first jump;
// Boxing_Toes' stretch where the copy's wrists are out of reach),
// with the values measured on those frames; the normal build runs the long pieces.
#if defined(__SANITIZE_ADDRESS__)
#define MIMIC_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MIMIC_TEST_SANITIZED 1
#endif
#endif
#if defined(MIMIC_TEST_SANITIZED)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

namespace {

using mimic::character::ValidationOptions;
using mimic::character::ValidationResult;
using mimic::character::ValidationRun;

struct Hn {
    double left_arm, right_arm, chest, head;
};

Hn hn_rms(const ValidationRun& run) {
    const auto& m = run.summary.metrics;
    return {m.left_wrist.arm_normal.difference.rms(), m.right_wrist.arm_normal.difference.rms(), m.chest.difference.rms(),
            m.head.difference.rms()};
}

ValidationResult validate(const std::string& take, const ValidationOptions& options, const std::string& tag) {
    const std::filesystem::path out = mimic::test::temp_dir(tag);
    std::filesystem::remove_all(out);
    std::filesystem::create_directories(out);
    return mimic::character::validate_character(take, options, out);
}

void print(const ValidationResult& r) {
    const Hn o = hn_rms(r.runs[0]), p = hn_rms(r.runs[1]);
    const auto& j = r.runs[0].joints;
    std::printf("%d frames: original %.4f %.4f %.4f %.4f, proportioned %.4f %.4f %.4f %.4f, joints %.2f deg, waist %.4f %.4f %.4f m\n",
                r.frames, o.left_arm, o.right_arm, o.chest, o.head, p.left_arm, p.right_arm, p.chest, p.head,
                j.all_joints_rms_deg, j.waist_position_rms_m[0], j.waist_position_rms_m[1], j.waist_position_rms_m[2]);
}

// The defaults (docs/validate-character.md): joint ranges the take's + 90 deg, reach-limited wrist
// targets. Half of table 3.3, the target: arms 0.05, chest 0.055, head 0.14.

// 01_01's first 5 s (600 frames at 120 Hz: standing, then the first forward jumps), cmu41
// markers. Measured (arm normals left / right, chest, head): original 0.0016 / 0.0022 / 0.0000 /
// 0.0000, proportioned 0.0000 / 0.0000 / 0.0000 / 0.0000; joints 12.5 deg RMS, waist 0.028 /
// 0.052 / 0.020 m. (Ranges + 20 deg, the old default: proportioned chest / head 0.0059 / 0.0353
// here, 0.117 / 0.353 on the whole take.) Sanitized, the first 2 s (240 frames): all eight
// 0.0000 (Release and ASan/UBSan alike); joints 9.0 deg.
TEST(CharacterValidation, Cmu41MarkersOf01_01MeetHalfOfTable33OnBothCharacters) {
    MIMIC_REQUIRE_FILE(path, mimic::test::debian_bvh("01_01.bvh"));
    ValidationOptions options;
    options.max_frames = kSanitized ? 240 : 600;
    const ValidationResult r = validate(path, options, "character_validation_joints");
    ASSERT_EQ(r.frames, int(options.max_frames));
    ASSERT_EQ(r.runs.size(), 2U);
    print(r);
    const Hn original = hn_rms(r.runs[0]);
    const Hn proportioned = hn_rms(r.runs[1]);
    // The measured values with a margin (x1.5 + 0.002); all are under the target.
    const Hn o_max = kSanitized ? Hn{0.002, 0.002, 0.002, 0.002} : Hn{0.0045, 0.0055, 0.002, 0.002};
    const Hn p_max = Hn{0.002, 0.002, 0.002, 0.002};
    EXPECT_LT(original.left_arm, o_max.left_arm);
    EXPECT_LT(original.right_arm, o_max.right_arm);
    EXPECT_LT(original.chest, o_max.chest);
    EXPECT_LT(original.head, o_max.head);
    EXPECT_LT(proportioned.left_arm, p_max.left_arm);
    EXPECT_LT(proportioned.right_arm, p_max.right_arm);
    EXPECT_LT(proportioned.chest, p_max.chest);
    EXPECT_LT(proportioned.head, p_max.head);
    // Table 3.2 beside it: the base follows the take within centimetres (free base, no feet
    // task) and the joint angles within degrees, since the HN fixes what matters of the arms.
    // The wide ranges let the redundant chains leave the take's angles more (11.2 -> 16.7 deg on
    // the whole take), which table 3.3 does not see.
    const auto& j = r.runs[0].joints;
    EXPECT_EQ(j.frames, int(options.max_frames));
    for (double v : j.waist_position_rms_m) EXPECT_LT(v, 0.1);
    EXPECT_LT(j.all_joints_rms_deg, 16.0);
    EXPECT_GT(j.all_joints_rms_deg, 3.0);  // joint angles are not what the method keeps (table 3.2)
}

// Boxing_Toes' first 8 s (800 frames at 100 Hz). With the take's range + 20 deg the collars,
// elbows, neck and head of the solved character sat at their limits over frames 300-750 (the
// redundant arms wandered into another branch than the take's): chest and head missed on both
// characters. Over 0.7-1.6 s the boxer spreads the arms wider than the copy's 0.8 arms reach (both
// wrists 7-9 cm short): without the reach limit the wrist level, above chest, waist and head,
// turned the copy's trunk for them (chest / head 0.2016 / 0.1353 here). Measured at the defaults:
// original 0.0089 / 0.0170 / 0.0015 / 0.0082, proportioned 0.0183 / 0.0184 / 0.0135 / 0.0645.
// Sanitized, the first 3 s (300 frames, the same stretch), Release and ASan/UBSan alike: original
// 0.0089 / 0.0233 / 0.0013 / 0.0097, proportioned 0.0228 / 0.0238 / 0.0225 / 0.0949.
TEST(CharacterValidation, Cmu41MarkersOfBoxingMeetHalfOfTable33OnBothCharacters) {
    MIMIC_REQUIRE_FILE(path, mimic::test::debian_bvh("Boxing_Toes.bvh"));
    ValidationOptions options;
    options.max_frames = kSanitized ? 300 : 800;
    const ValidationResult r = validate(path, options, "character_validation_boxing");
    ASSERT_EQ(r.runs.size(), 2U);
    print(r);
    const Hn original = hn_rms(r.runs[0]);
    const Hn proportioned = hn_rms(r.runs[1]);
    // The original: measured values with a margin.
    EXPECT_LT(original.left_arm, 0.015);
    EXPECT_LT(original.right_arm, 0.037);
    EXPECT_LT(original.chest, 0.004);
    EXPECT_LT(original.head, 0.017);
    // The copy: the out-of-reach stretch is path dependent (1e-15 perturbations move it), so the
    // bounds are the target itself: measured 2-4x under it on the chest and head.
    EXPECT_LT(proportioned.left_arm, 0.05);
    EXPECT_LT(proportioned.right_arm, 0.05);
    EXPECT_LT(proportioned.chest, 0.055);
    EXPECT_LT(proportioned.head, 0.14);
}

}  // namespace
