// The character validation of the thesis's chapter 3 (section 3.3.2): a skeleton take's own
// skeleton, made a URDF character, is animated through markers synthesized on the take and the
// prioritized stack, so the result can be scored against the take's true joint angles (table 3.2)
// and against the HN properties (table 3.3); a copy with other limb lengths (arms x0.8, legs x1.2)
// shows the transfer to other proportions. docs/validate-character.md.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "src/character/skeleton_character.hpp"
#include "formats/robot_motion.hpp"
#include "src/pipeline/retarget_take.hpp"

namespace mimic::character {

// ValidationOptions::marker_set naming the skeleton's joint centres (src/hn/skeleton_hn.hpp).
inline constexpr const char* kJointPointsMarkerSet = "joints";

struct ValidationOptions {
    // Synthesized on the take (src/hn/synthetic_markers.hpp): a marker set (cmu41), or
    // "joints", the skeleton's joint centres (docs/validate-character.md).
    std::string marker_set = "cmu41";
    double noise_mm = 0.0;
    std::size_t max_frames = 0;        // only the take's first frames (after its T-pose); 0: all
    double arm_scale = 0.8;            // the proportioned copy (thesis 3.3.2, figure 3.16)
    double leg_scale = 1.2;
    // CharacterOptions::limit_margin_deg. 90, not the builder's 20: the proportioned copy needs
    // angles the take never shows (its collars and neck sat on the + 20 deg limits and its chest
    // and head missed table 3.3; docs/validate-character.md, "The default joint ranges").
    double limit_margin_deg = 90.0;
    std::string stack = "character";   // built-in stack name or file (samples/stacks/character.json)
    // Reach-limited wrist targets (FrameSolverOptions::limit_wrist_reach): an arm that cannot
    // reach its target does not turn the trunk (docs/validate-character.md).
    bool limit_wrist_reach = true;
    // human.calibration.target_height_m 0 (the default): the performer's height, scale 1;
    // align_head off: the head target is the HN head, where the character's own head is; the feet
    // fixed, the validation of the thesis's chapter 3 (its table 3.3 is of the feet-fixed method).
    pipeline::RetargetOptions retarget = [] {
        pipeline::RetargetOptions o;
        o.align_head = false;
        o.mode = pipeline::BalanceMode::feet_fixed;
        return o;
    }();
};

// Table 3.2: RMS between the take's motion and the character's, per joint angle (deg) and for the
// waist (base) frame: x, y, z (m) and roll, pitch, yaw (deg).
struct JointComparison {
    std::vector<std::pair<std::string, double>> joint_rms_deg;  // every character joint
    std::vector<std::pair<std::string, double>> left_arm_rms_deg;  // the left arm's, as table 3.2
    double all_joints_rms_deg = 0.0;
    std::array<double, 3> waist_position_rms_m{};
    std::array<double, 3> waist_rpy_rms_deg{};
    double alignment_yaw_deg = 0.0;  // the constant yaw removed between floor frame and take frame
    int frames = 0;
};

struct ValidationRun {
    std::string label;                 // "original" or "proportioned"
    double arm_scale = 1.0, leg_scale = 1.0;
    std::filesystem::path folder;      // its retarget outputs
    pipeline::RetargetSummary summary; // HN-property RMS (table 3.3) in summary.metrics
    JointComparison joints;            // only for the original: the copy has no true angles
};

struct ValidationResult {
    std::string input;
    std::string marker_set;
    double character_height_m = 0.0;
    int frames = 0;
    std::vector<ValidationRun> runs;
};

// Writes into out_dir (existing, empty; the caller stages it): markers.trc, and per run a folder
// with character.urdf, character.map.json and the retarget outputs; validation.json and
// validation.md. Throws FormatError naming the take for a skeleton that is not a humanoid.
ValidationResult validate_character(const std::string& skeleton_take, const ValidationOptions& options,
                                    const std::filesystem::path& out_dir);

// Table 3.2's comparison of a solved motion with the take's reference motion (character_motion).
JointComparison compare_with_reference(const SkeletonCharacter& character, const Eigen::MatrixXd& reference,
                                       const RobotMotion& solved);

}  // namespace mimic::character
