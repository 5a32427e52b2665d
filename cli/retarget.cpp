// mimic retarget TAKE --robot hrp2|FILE.urdf [--map M] [--stack S] -o DIR: the feet-fixed
// retargeting of one capture (docs/retarget.md). DIR appears whole or not at all.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "cli/cleaning_args.hpp"
#include "cli/commands.hpp"
#include "formats/output_folder.hpp"
#include "formats/staged_directory.hpp"
#include "src/pipeline/retarget_take.hpp"

namespace mimic::cli {

namespace {

void print_summary(const pipeline::RetargetSummary& s, const std::string& dir) {
    const eval::RetargetMetrics& m = s.metrics;
    char line[512];
    std::snprintf(line, sizeof line, "mimic retarget: %d frames, %.2f s at %.1f Hz -> %s\n", s.frames, s.duration_s,
                  s.rate_hz, dir.c_str());
    std::cout << line;
    std::snprintf(line, sizeof line,
                  "  mode %s: %d steps, %d footprints (%d adjusted to the robot's limits); stance feet slide %.2f mm, "
                  "sink %.2f mm, float %.2f mm\n",
                  m.stepping.mode.c_str(), m.stepping.steps, m.stepping.footprints, m.stepping.footprints_adjusted,
                  1e3 * m.feet.slide_max_m, 1e3 * m.feet.penetration_max_m, 1e3 * m.feet.stance_float_max_m);
    std::cout << line;
    std::snprintf(line, sizeof line,
                  "  RMS: CoM %.2f mm, head %.2f mm, left wrist %.1f mm, right wrist %.1f mm; head %.2f deg, chest "
                  "%.2f deg, waist %.2f deg\n",
                  1e3 * m.com.norm.rms(), 1e3 * m.head_position.norm.rms(), 1e3 * m.left_wrist.position.norm.rms(),
                  1e3 * m.right_wrist.position.norm.rms(), m.head.angle_deg.rms(), m.chest.angle_deg.rms(),
                  m.waist.angle_deg.rms());
    std::cout << line;
    std::snprintf(line, sizeof line,
                  "  in range (their own joints reach the target): head %.2f deg on %d frames, chest %.2f deg on %d\n",
                  m.head_in_range.angle_deg.rms(), m.head_in_range.angle_deg.count(), m.chest_in_range.angle_deg.rms(),
                  m.chest_in_range.angle_deg.count());
    std::cout << line;
    std::snprintf(line, sizeof line,
                  "  worst: CoM %.2f mm, head %.2f mm, left wrist %.1f mm, right wrist %.1f mm; unreachable wrist "
                  "frames: left %d, right %d\n",
                  1e3 * m.worst_com_m, 1e3 * m.worst_head_m, 1e3 * m.worst_left_wrist_m, 1e3 * m.worst_right_wrist_m,
                  m.left_wrist.unreachable.norm.count(), m.right_wrist.unreachable.norm.count());
    std::cout << line;
    std::snprintf(line, sizeof line, "  violations: joint position %d, joint velocity %d; ", m.violations.joint_position,
                  m.violations.joint_velocity);
    std::cout << line;
    // The ZMP and its margin only where the feet carry a tenth of the weight: elsewhere the
    // division by the vertical force puts it metres away, which says nothing about balance.
    if (m.zmp_frames > 0)
        std::snprintf(line, sizeof line,
                      "ZMP inside the support polygon %.1f%% of %d frames (margin: min %.1f mm, median %.1f mm)",
                      100.0 * m.zmp_inside_fraction(), m.zmp_frames, 1e3 * m.zmp_min_margin_m,
                      1e3 * m.zmp_median_margin_m);
    else
        std::snprintf(line, sizeof line, "no frame with a ZMP");
    std::cout << line;
    if (m.zmp_unloaded_frames > 0)
        std::cout << "; " << m.zmp_unloaded_frames
                  << " frames left out, the feet carrying under 10% of the weight (the ZMP is not defined there)";
    std::cout << '\n';
    std::cout << "  self-collisions: " << eval::describe_self_collisions(m.self_collisions, m.frames) << '\n';
    std::cout << "  smoothness: " << eval::describe_smoothness(m.smoothness) << '\n';
    std::snprintf(line, sizeof line, "  speed: %.0f frames/s (IK %.1f us/frame median, %.1f p99; %.2f iterations/frame)\n",
                  m.frames_per_second, m.ik_us_median, m.ik_us_p99, m.iterations_mean);
    std::cout << line;
    for (const std::string& reason : m.feet_fixed.reasons) std::cout << "  not a feet-fixed take: " << reason << '\n';
}

}  // namespace

void add_retarget_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("retarget", "Retarget a capture onto a robot: feet fixed (thesis chapter 4) or stepping (chapter 5)");
    struct Args {
        std::string take, robot, map, stack, output, mode = "auto";
        pipeline::RetargetOptions options;
        bool raw_head = false, overwrite = false;
        CleaningArgs cleaning;
    };
    auto a = std::make_shared<Args>();
    cmd->add_option("TAKE", a->take, "marker take: C3D or TRC")->required();
    cmd->add_option("--robot", a->robot, "built-in robot (hrp2) or a URDF file; Unitree's g1_29dof_rev_1_0.urdf and h1.urdf "
                    "(not shipped) get their built-in maps from the file name")->required();
    cmd->add_option("--map", a->map, "robot map JSON (default: the built-in map, or guessed from the URDF)");
    cmd->add_option("--mode", a->mode, "balance: auto (the default: stepping when the performer steps or a foot travels), "
                    "feet-fixed (the feet stay where they start; CoM anticipation) or stepping (planned footprints, "
                    "the CoM by preview control; writes stances.csv and footprints.csv; docs/stepping.md)")
        ->check(CLI::IsMember({"auto", "feet-fixed", "stepping"}));
    cmd->add_option("--stack", a->stack, "task stack: built-in feet_fixed (the default with the feet fixed), stepping (the default when stepping), head_first (the head's direction above its position), thesis_8_levels (the thesis's stack) or character, or a "
                    "JSON file (docs/retarget.md)");
    cmd->add_option("-o,--output", a->output,
                    "output folder, written whole; an earlier mimic retarget output there is replaced, any other "
                    "non-empty folder refused")
        ->required();
    cmd->add_flag("--overwrite", a->overwrite, "replace the output folder even when it holds files mimic did not write");
    cmd->add_option("--markerset", a->options.human.marker_set, "marker set: " + kMarkerSetHelp + "; default: chosen from the labels");
    cmd->add_option("--subject", a->options.human.subject, kSubjectHelp);
    cmd->add_option("--alpha", a->options.com.alpha, "CoM anticipation alpha, double support (thesis: 0.12)")
        ->check(CLI::Range(0.0, 10.0));
    cmd->add_option("--beta", a->options.com.beta, "CoM anticipation beta in s, single support (thesis: 0.01)")
        ->check(CLI::Range(0.0, 10.0));
    cmd->add_option("--iterations", a->options.ik.max_iterations, "IK iterations per frame at most (default 20)")
        ->check(CLI::Range(1, 1000));
    cmd->add_option("--max-acceleration", a->options.ik.max_acceleration,
                    "joint acceleration bound in rad/s^2 for every joint (default 0: none; see docs/retarget.md)")
        ->check(CLI::Range(0.0, 1e6));
    cmd->add_flag("--avoid-self-collision", a->options.ik.avoid_self_collision,
                  "keep the robot's links 2 cm apart in the IK (an inequality level below the CoM and the head "
                  "position; costs tracking and IK time, see docs/retarget.md)");
    cmd->add_flag("--robot-acceleration-bound", a->options.ik.robot_acceleration_bound,
                  "bound each joint's acceleration by what its motor can give what it swings (effort / inertia at "
                  "the starting posture; metrics.json ik.acceleration_bound; docs/retarget.md)");
    cmd->add_flag("--raw-head", a->raw_head, "track the HN head as it is (no alignment at the standing posture)");
    add_cleaning_options(*cmd, a->cleaning);
    cmd->footer("Example: mimic retarget take.c3d --robot hrp2 -o out/take\n"
                "Writes motion.csv, motion.json, targets.csv, tracking.csv (per frame: task errors, reach, ZMP and its\n"
                "margin), metrics.json and report.md into the folder. See docs/retarget.md.");
    cmd->callback([a] {
        const OutputFolderClaim claim = claim_output_folder(a->output, retarget_output_kind(), a->overwrite);
        a->options.align_head = !a->raw_head;
        a->options.mode = pipeline::parse_balance_mode(a->mode);
        apply_cleaning_args(a->cleaning, a->options.human.cleaning);
        const retarget::RobotSetup setup = retarget::load_robot_setup(a->robot, a->map, a->stack);
        std::cout << retarget::describe_map_guess(setup) << std::flush;
        StagedDirectory dir(a->output);
        const pipeline::RetargetSummary summary = pipeline::retarget_take(a->take, setup, a->options, dir.staging());
        dir.commit();
        if (!claim.note.empty()) std::cerr << "mimic retarget: " << claim.note << '\n';
        // Samples the cleaning rejected as impossible change what was retargeted: say so here,
        // not only in report.md (capture::impossible_summary writes the note).
        for (const std::string& n : summary.notes)
            if (n.rfind("cleaning: ", 0) == 0 && n.find(" treated as missing") != std::string::npos)
                std::cerr << "mimic retarget: " << n << '\n';
        print_summary(summary, a->output);
    });
}

}  // namespace mimic::cli
