#include "src/report/retarget_report.hpp"

#include <cstdio>
#include <sstream>

#include "formats/atomic_file.hpp"

namespace mimic::report {

namespace {

std::string num(double v, const char* format = "%.4f") {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

std::string mm(double metres) { return num(metres * 1000.0, "%.2f"); }
std::string deg(double d) { return num(d, "%.2f"); }

std::string xyz_mm(const eval::PositionRms& p) {
    return "X " + mm(p.x.rms()) + " Y " + mm(p.y.rms()) + " Z " + mm(p.z.rms());
}

std::string py_deg(const eval::DirectionRms& d) {
    return "P " + deg(d.pitch_deg.rms()) + " Y " + deg(d.yaw_deg.rms());
}

}  // namespace

std::string retarget_report_markdown(const eval::RetargetMetrics& m) {
    std::ostringstream o;
    o << "# Retargeting report: " << m.input << " on " << m.robot << "\n\n";
    o << m.frames << " frames at " << num(m.rate_hz, "%.1f") << " Hz (" << num(m.duration_s, "%.2f")
      << " s); robot " << m.urdf << ", map " << m.map_origin << ", stack " << m.stack_file
      << " (feet fixed, thesis chapter 4).\n\n";

    o << "## Tracking: RMS between the targets (scaled HN) and the robot\n\n"
         "In the style of the thesis's table 4.1; the thesis's figures are the HRP-2 dance of section 4.5.2. "
         "Positions in mm, orientations in degrees (roll, pitch, yaw parts: an HN orientation vector has no "
         "roll, so only pitch and yaw are compared).\n\n";
    o << "| property | RMS position (mm) | parts | RMS orientation (deg) | parts | thesis |\n";
    o << "|---|---|---|---|---|---|\n";
    o << "| CoM (x, y) | " << mm(m.com.norm.rms()) << " | X " << mm(m.com.x.rms()) << " Y " << mm(m.com.y.rms())
      << " | - | - | ~0 |\n";
    o << "| head | " << mm(m.head_position.norm.rms()) << " | " << xyz_mm(m.head_position) << " | "
      << deg(m.head.angle_deg.rms()) << " | " << py_deg(m.head) << " | ~0 m; 4.09 deg (R 11.8 P 0.22 Y 0.26) |\n";
    o << "| left wrist | " << mm(m.left_wrist.position.norm.rms()) << " | " << xyz_mm(m.left_wrist.position) << " | "
      << deg(m.left_wrist.orientation_deg.rms()) << " | - | 20 mm (X 13 Y 20 Z 300) |\n";
    o << "| right wrist | " << mm(m.right_wrist.position.norm.rms()) << " | " << xyz_mm(m.right_wrist.position)
      << " | " << deg(m.right_wrist.orientation_deg.rms()) << " | - | 50 mm (X 50 Y 17 Z 80) |\n";
    o << "| chest | - | - | " << deg(m.chest.angle_deg.rms()) << " | " << py_deg(m.chest)
      << " | 4.2 deg (R 1.1 P 6.7 Y 4.8) |\n";
    o << "| waist | - | - | " << deg(m.waist.angle_deg.rms()) << " | " << py_deg(m.waist)
      << " | 6.4 deg (R 1.1 P 4.62 Y 0.52) |\n\n";
    o << "Pitch and yaw are the parts of the angle about the horizontal and the vertical axis (total^2 = "
         "pitch^2 + yaw^2)" << (m.waist_heading ? "; the waist is a heading (the HN "
         "waist vector lies on the floor), so only its yaw is compared" : "") << ". In range: the frames whose "
         "target the link's own joints reach from the solved posture, joints in their ranges (the neck for the "
         "head, the chest joints for the chest): head " << deg(m.head_in_range.angle_deg.rms()) << " deg on "
      << m.head_in_range.angle_deg.count() << " of " << m.frames << " frames (" << py_deg(m.head_in_range)
      << "), chest " << deg(m.chest_in_range.angle_deg.rms()) << " deg on " << m.chest_in_range.angle_deg.count()
      << " (" << py_deg(m.chest_in_range) << ").\n\n";

    o << "## Wrist reach\n\n"
         "A wrist target is reachable when the arm alone, joints in their ranges, gets the wrist within 2 mm of "
         "it (the rest of the robot as solved); the others' error is reported apart. Beyond the arm's length: "
         "targets further from the shoulder than the arm stretched out.\n\n";
    o << "| wrist | arm length (m) | beyond it (frames) | reachable frames | RMS there (mm) | unreachable frames | RMS there (mm) |\n";
    o << "|---|---|---|---|---|---|---|\n";
    for (const auto& [name, w] : {std::pair{"left", &m.left_wrist}, std::pair{"right", &m.right_wrist}}) {
        o << "| " << name << " | " << num(w->arm_length_m, "%.3f") << " | " << w->beyond_arm_length_frames << " | "
          << w->reachable.norm.count() << " | "
          << mm(w->reachable.norm.rms()) << " | " << w->unreachable.norm.count() << " | "
          << mm(w->unreachable.norm.rms()) << " |\n";
    }

    o << "\n## HN properties (table 3.3 style: RMS of the norm of the vector difference)\n\n";
    o << "| property | RMS | thesis table 3.3 |\n|---|---|---|\n";
    o << "| left arm normal | " << num(m.left_wrist.arm_normal.difference.rms()) << " | 0.103 |\n";
    o << "| right arm normal | " << num(m.right_wrist.arm_normal.difference.rms()) << " | 0.136 |\n";
    o << "| chest normal | " << num(m.chest.difference.rms()) << " | 0.110 |\n";
    o << "| head normal | " << num(m.head.difference.rms()) << " | 0.284 |\n";

    o << "\n## Limits and balance\n\n";
    o << "- joint position violations: " << m.violations.joint_position << " joint-frames (worst excess "
      << num(m.violations.worst_position_excess, "%.2e") << ")\n";
    o << "- joint velocity violations: " << m.violations.joint_velocity << " joint-frames (fastest "
      << num(100.0 * m.violations.worst_velocity_ratio, "%.1f") << "% of its limit)\n";
    if (m.zmp_frames > 0) {
        o << "- multi-body ZMP inside the support polygon: " << num(100.0 * m.zmp_inside_fraction(), "%.1f")
          << "% of " << m.zmp_frames << " frames; smallest margin " << mm(m.zmp_min_margin_m) << " mm";
        if (m.zmp_worst_frame >= 0) o << " at frame " << m.zmp_worst_frame;
        o << ", median " << mm(m.zmp_median_margin_m) << " mm";
    } else {
        o << "- multi-body ZMP: defined on no frame";
    }
    if (m.zmp_unloaded_frames > 0)
        o << "; " << m.zmp_unloaded_frames
          << " frames left out (no ZMP, no margin): the vertical ground force is under 10% of the weight there "
             "(the motion would lift the feet off)";
    o << "\n- self-collisions: " << eval::describe_self_collisions(m.self_collisions, m.frames) << "\n";
    o << "- smoothness: " << eval::describe_smoothness(m.smoothness)
      << " (a reversal: a velocity that changes sign between two steps both faster than 5% of the joint's limit, "
         "or 0.05 m/s for a point; docs/retarget.md)\n";
    o << "- stance: " << m.double_support_frames << " frames double support, " << m.single_support_frames
      << (m.stepping.mode == "stepping" ? " single support\n"
                                        : " single support (the robot's feet stay fixed; single support moves the CoM "
                                          "target onto the support foot)\n");

    o << "\n## Feet and stepping\n\n";
    o << "- mode: **" << m.stepping.mode << "**; " << m.stepping.steps << " steps, " << m.stepping.footprints
      << " footprints, " << m.stepping.footprints_adjusted << " adjusted to the robot's step limits\n";
    o << "- stance feet: " << m.feet.stances << " stances, slide at most " << num(1000.0 * m.feet.slide_max_m, "%.3f")
      << " mm; soles at most " << num(1000.0 * m.feet.penetration_max_m, "%.3f") << " mm into the floor and "
      << num(1000.0 * m.feet.stance_float_max_m, "%.3f") << " mm above it in stance\n";
    if (m.feet.landings > 0)
      o << "- landings: " << m.feet.landings << ", the fastest at " << num(100.0 * m.feet.landing_speed_max_m_s, "%.2f")
        << " cm/s\n";
    o << "- planned CoM: its cart-table ZMP follows the ZMP reference within " << num(1000.0 * m.zmp_reference_tracking_rms_m, "%.2f")
      << " mm RMS\n";

    o << "\n## Does the take suit feet-fixed retargeting?\n\n";
    const eval::FeetFixedCheck& f = m.feet_fixed;
    o << "- performer's feet: travel up to " << num(f.left_foot_travel_m, "%.3f") << " m (left), "
      << num(f.right_foot_travel_m, "%.3f") << " m (right), robot scale\n";
    o << "- performer's faster hand: " << num(f.hand_speed_median_mps, "%.2f") << " m/s median, "
      << num(f.hand_speed_p95_mps, "%.2f") << " p95, " << num(f.hand_speed_peak_mps, "%.2f") << " peak; over 1 m/s on "
      << num(100.0 * f.fast_hand_fraction, "%.1f") << "% of the frames (thesis section 4.5.5: the limit of feet-fixed HRP-2)\n";
    o << "- frames with a joint at its velocity limit: " << num(100.0 * f.velocity_limit_fraction, "%.1f") << "%\n";
    if (f.suitable()) o << "- **yes**: the feet stay, the hands are slow, the joints have speed to spare\n";
    for (const auto& r : f.reasons) o << "- **no**: " << r << "\n";
    o << "- this run kept the balance **" << m.stepping.mode << "** (`--mode`; the notes say why)\n";

    o << "\n## Solver and speed\n\n";
    o << "- iterations per frame: mean " << num(m.iterations_mean, "%.2f") << ", max " << m.iterations_max << "; "
      << m.frames_at_iteration_cap << " frames at the cap, " << m.frames_not_converged
      << " frames not converged to the tolerance (lower-priority tasks that conflict with higher ones stay "
         "unsolved by design)\n";
    o << "- whole pipeline " << num(m.frames_per_second, "%.0f") << " frames/s; IK " << num(m.ik_us_median, "%.1f")
      << " us per frame median, " << num(m.ik_us_p99, "%.1f") << " us p99 (thesis: about 30 ms per frame)\n";
    if (!m.notes.empty()) {
        o << "\n## Notes\n\n";
        for (const auto& n : m.notes) o << "- " << n << "\n";
    }
    return o.str();
}

void write_retarget_report(const eval::RetargetMetrics& m, const std::string& path) {
    const std::string text = retarget_report_markdown(m);
    write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace mimic::report
