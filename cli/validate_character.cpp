// mimic validate-character TAKE.bvh -o DIR: the character validation of the thesis's chapter 3.
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.hpp"
#include "formats/staged_directory.hpp"
#include "src/character/character_validation.hpp"
#include "src/character/validation_folder.hpp"

namespace mimic::cli {

void add_validate_character_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "validate-character",
        "Retarget a skeleton take onto its own skeleton made a URDF character, and onto a copy with other "
        "limb lengths, and score the result against the take's true joint angles (thesis tables 3.2 and 3.3)");
    struct Args {
        std::string file, output;
        character::ValidationOptions options;
        bool overwrite = false;
    };
    auto a = std::make_shared<Args>();
    cmd->add_option("TAKE", a->file, "skeleton take: BVH or FBX (the leading T-pose of CMU conversions is dropped)")->required();
    cmd->add_option("-o,--output", a->output,
                    "output folder, written whole or not at all; an earlier validation there is replaced, any other "
                    "non-empty folder refused")
        ->required();
    cmd->add_flag("--overwrite", a->overwrite, "replace the output folder even when it holds files mimic did not write");
    cmd->add_option("--markerset", a->options.marker_set,
                    "marker set synthesized on the take: cmu41 (default), joints (the skeleton's joint centres), or a " +
                        kMarkerSetHelp + " with a placement");
    cmd->add_option("--frames", a->options.max_frames, "only the first N frames of the take (default: all)");
    cmd->add_option("--noise-mm", a->options.noise_mm, "Gaussian marker noise, mm per coordinate (default 0)")
        ->check(CLI::Range(0.0, 100.0));
    cmd->add_option("--arm-scale", a->options.arm_scale, "arm length factor of the proportioned copy (default 0.8)")
        ->check(CLI::Range(0.3, 3.0));
    cmd->add_option("--leg-scale", a->options.leg_scale, "leg length factor of the proportioned copy (default 1.2)")
        ->check(CLI::Range(0.3, 3.0));
    cmd->add_option("--limit-margin-deg", a->options.limit_margin_deg,
                    "joint ranges of the characters: the take's range widened by this (default 90)")
        ->check(CLI::Range(0.0, 180.0));
    cmd->add_option("--stack", a->options.stack, "task stack: built-in name or JSON file (default: character)");
    cmd->add_flag("!--no-reach-limit", a->options.limit_wrist_reach,
                  "aim the wrists at their targets even beyond the arm's reach (default: an out-of-reach target is "
                  "pulled onto the reach, so it does not turn the trunk)");
    cmd->footer(
        "Writes DIR/markers.trc, DIR/original/ and DIR/proportioned/ (character.urdf, character.map.json and the\n"
        "retarget outputs), DIR/validation.json and DIR/validation.md. See docs/validate-character.md.\n"
        "Example: mimic validate-character /usr/share/assimp/models/BVH/01_01.bvh -o out/validation");
    cmd->callback([a] {
        const OutputFolderClaim claim = claim_output_folder(a->output, character::validation_output_kind(), a->overwrite);
        StagedDirectory staged(a->output);
        const character::ValidationResult r = character::validate_character(a->file, a->options, staged.staging());
        staged.commit();
        if (!claim.note.empty()) std::cerr << "validate-character: " << claim.note << '\n';
        std::cout << "validate-character: " << r.input << ", " << r.frames << " frames, character "
                  << std::fixed << std::setprecision(3) << r.character_height_m << " m\n";
        std::cout << "  HN-property RMS (thesis table 3.3: arms 0.103 / 0.136, chest 0.110, head 0.284)\n";
        for (const auto& run : r.runs) {
            const auto& m = run.summary.metrics;
            std::cout << "  " << std::left << std::setw(13) << run.label << std::right << std::setprecision(4)
                      << " left arm " << m.left_wrist.arm_normal.difference.rms() << ", right arm "
                      << m.right_wrist.arm_normal.difference.rms() << ", chest " << m.chest.difference.rms()
                      << ", head " << m.head.difference.rms() << "\n";
            if (run.joints.frames > 0)
                std::cout << "  " << std::setw(13) << std::left << "" << std::right << std::setprecision(2)
                          << " joint RMS " << run.joints.all_joints_rms_deg << " deg over "
                          << run.joints.joint_rms_deg.size() << " angles; waist " << std::setprecision(4)
                          << run.joints.waist_position_rms_m[0] << " / " << run.joints.waist_position_rms_m[1] << " / "
                          << run.joints.waist_position_rms_m[2] << " m\n";
        }
        std::cout << "  written to " << a->output << " (validation.md)\n";
    });
}

}  // namespace mimic::cli
