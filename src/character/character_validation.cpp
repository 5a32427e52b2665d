#include "src/character/character_validation.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "formats/atomic_file.hpp"
#include "formats/format_error.hpp"
#include "formats/marker_writers.hpp"
#include "formats/motion_csv.hpp"
#include "formats/skeleton_reader.hpp"
#include "src/hn/marker_placement.hpp"
#include "src/hn/synthetic_markers.hpp"
#include "formats/capture_file.hpp"
#include "src/hn/hn_take.hpp"
#include "src/hn/skeleton_hn.hpp"
#include "src/core/embedded_samples.hpp"

namespace mimic::character {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

double wrapped(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

Eigen::Quaterniond base_rotation(const Eigen::Ref<const Eigen::VectorXd>& q) {
    return Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized();
}

void write_text(const std::filesystem::path& path, const std::string& text) {
    write_file_atomically(path.string(), [&](std::ostream& out) { out << text; });
}

// Thesis table 3.2 and 3.3 figures (REFERENCE section 10).
constexpr std::array<double, 5> kThesisLeftArmDeg = {14.63, 23.90, 11.01, 22.79, 18.59};
constexpr double kThesisWaistM[3] = {0.024, 0.037, 0.014};
constexpr double kThesisWaistDeg[3] = {1.53, 3.95, 3.67};

// The joint centres of samples/skeletons/joint_points.json as a marker placement.
hn::MarkerPlacement joint_point_placement() {
    std::string_view text;
    if (!embedded_sample("skeletons/joint_points.json", text))
        throw FormatError("skeletons/joint_points.json", "built-in file missing from this build");
    return hn::parse_marker_placement(text, "skeletons/joint_points.json");
}

std::string fixed(double v, int digits) {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(digits);
    s << v;
    return s.str();
}

}  // namespace

JointComparison compare_with_reference(const SkeletonCharacter& character, const Eigen::MatrixXd& reference,
                                       const RobotMotion& solved) {
    JointComparison out;
    const Eigen::Index frames = std::min<Eigen::Index>(reference.rows(), Eigen::Index(solved.frame_count()));
    out.frames = int(frames);
    if (frames == 0) return out;

    // The solved motion lives in the floor frame of the calibrated markers, the reference in the
    // take's frame turned upright: they differ by a constant yaw and shift fixed at calibration.
    // Remove the least-squares yaw + shift over the base trajectory (2D Procrustes on x, y; mean
    // for z) so the waist RMS measures motion, not the choice of origin.
    Eigen::Vector3d mean_ref = Eigen::Vector3d::Zero(), mean_sol = Eigen::Vector3d::Zero();
    for (Eigen::Index f = 0; f < frames; ++f) {
        mean_ref += reference.row(f).head<3>().transpose();
        mean_sol += solved.q.col(f).head<3>();
    }
    mean_ref /= double(frames);
    mean_sol /= double(frames);
    double sxx = 0.0, sxy = 0.0;
    for (Eigen::Index f = 0; f < frames; ++f) {
        const Eigen::Vector3d a = reference.row(f).head<3>().transpose() - mean_ref;
        const Eigen::Vector3d b = solved.q.col(f).head<3>() - mean_sol;
        sxx += a.x() * b.x() + a.y() * b.y();
        sxy += a.x() * b.y() - a.y() * b.x();
    }
    // With a nearly stationary base the positions cannot fix the yaw; the base headings can.
    Eigen::Vector2d heading = Eigen::Vector2d::Zero();
    for (Eigen::Index f = 0; f < frames; ++f) {
        const Eigen::Matrix3d E = base_rotation(solved.q.col(f)).toRotationMatrix() *
                                  base_rotation(reference.row(f).transpose()).toRotationMatrix().transpose();
        heading += Eigen::Vector2d(E(0, 0), E(1, 0));
    }
    const double yaw = std::atan2(heading.y() + sxy, heading.x() + sxx);
    out.alignment_yaw_deg = yaw * kDeg;
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d shift = mean_sol - Rz * mean_ref;

    std::array<double, 3> sp{}, sr{};
    for (Eigen::Index f = 0; f < frames; ++f) {
        const Eigen::Vector3d p_ref = Rz * reference.row(f).head<3>().transpose() + shift;
        const Eigen::Vector3d dp = solved.q.col(f).head<3>() - p_ref;
        const Eigen::Matrix3d R_ref = Rz * base_rotation(reference.row(f).transpose()).toRotationMatrix();
        const Eigen::Matrix3d E = R_ref.transpose() * base_rotation(solved.q.col(f)).toRotationMatrix();
        const Eigen::Vector3d ypr = tait_bryan_angles(E, 2, 1, 0);  // yaw, pitch, roll
        for (int k = 0; k < 3; ++k) sp[std::size_t(k)] += dp[k] * dp[k];
        sr[0] += ypr[2] * ypr[2];
        sr[1] += ypr[1] * ypr[1];
        sr[2] += ypr[0] * ypr[0];
    }
    for (std::size_t k = 0; k < 3; ++k) {
        out.waist_position_rms_m[k] = std::sqrt(sp[k] / double(frames));
        out.waist_rpy_rms_deg[k] = std::sqrt(sr[k] / double(frames)) * kDeg;
    }

    const std::string left_arm[3] = {
        character.skeleton_joint_name(hn::SkeletonRole::left_shoulder),
        character.skeleton_joint_name(hn::SkeletonRole::left_elbow),
        character.skeleton_joint_name(hn::SkeletonRole::left_wrist)};
    double all = 0.0;
    int all_n = 0;
    for (std::size_t k = 0; k < character.joint_names.size(); ++k) {
        const std::string& name = character.joint_names[k];
        const auto it = std::find(solved.joint_names.begin(), solved.joint_names.end(), name);
        if (it == solved.joint_names.end())
            throw FormatError(name, "joint of the character missing from the solved motion");
        const Eigen::Index row = 7 + Eigen::Index(it - solved.joint_names.begin());
        double s = 0.0;
        for (Eigen::Index f = 0; f < frames; ++f) {
            const double d = wrapped(solved.q(row, f) - reference(f, Eigen::Index(7 + k)));
            s += d * d;
        }
        const double rms = std::sqrt(s / double(frames)) * kDeg;
        out.joint_rms_deg.emplace_back(name, rms);
        all += s;
        all_n += int(frames);
        for (const std::string& prefix : left_arm)
            if (name.rfind(prefix + "_", 0) == 0 && name.size() == prefix.size() + 2)
                out.left_arm_rms_deg.emplace_back(name, rms);
    }
    out.all_joints_rms_deg = all_n > 0 ? std::sqrt(all / all_n) * kDeg : 0.0;
    return out;
}

namespace {

nlohmann::json run_json(const ValidationRun& run) {
    const eval::RetargetMetrics& m = run.summary.metrics;
    nlohmann::json j = {{"label", run.label},
                        {"arm_scale", run.arm_scale},
                        {"leg_scale", run.leg_scale},
                        {"folder", run.folder.filename().string()},
                        {"hn_property_rms",
                         {{"left_arm_normal", m.left_wrist.arm_normal.difference.rms()},
                          {"right_arm_normal", m.right_wrist.arm_normal.difference.rms()},
                          {"chest_normal", m.chest.difference.rms()},
                          {"head_normal", m.head.difference.rms()},
                          {"waist_vector", m.waist.difference.rms()}}},
                        {"left_wrist_position_rms_m", m.left_wrist.position.norm.rms()},
                        {"right_wrist_position_rms_m", m.right_wrist.position.norm.rms()},
                        {"head_position_rms_m", m.head_position.norm.rms()}};
    if (run.joints.frames > 0) {
        nlohmann::json joints = nlohmann::json::object();
        for (const auto& [name, rms] : run.joints.joint_rms_deg) joints[name] = rms;
        nlohmann::json arm = nlohmann::json::object();
        for (const auto& [name, rms] : run.joints.left_arm_rms_deg) arm[name] = rms;
        j["joint_rms_deg"] = {{"all_joints", run.joints.all_joints_rms_deg}, {"left_arm", arm}, {"per_joint", joints}};
        j["waist_frame_rms"] = {{"x_m", run.joints.waist_position_rms_m[0]},
                                {"y_m", run.joints.waist_position_rms_m[1]},
                                {"z_m", run.joints.waist_position_rms_m[2]},
                                {"roll_deg", run.joints.waist_rpy_rms_deg[0]},
                                {"pitch_deg", run.joints.waist_rpy_rms_deg[1]},
                                {"yaw_deg", run.joints.waist_rpy_rms_deg[2]},
                                {"alignment_yaw_deg", run.joints.alignment_yaw_deg}};
    }
    return j;
}

std::string report_md(const ValidationResult& r) {
    std::ostringstream md;
    md << "# Character validation: " << r.input << "\n\n"
       << "The take's own skeleton as a URDF character (" << fixed(r.character_height_m, 3) << " m, "
       << r.frames << " frames), animated from " << r.marker_set << " markers synthesized on the take through the\n"
       << "chapter-3 stack with the base free (head position, wrists, chest, waist, head: the thesis's section 3.3.2 without the feet);\n"
       << "and a copy with other limb lengths. Method: docs/validate-character.md.\n\n"
       << "## HN properties (thesis table 3.3): RMS of the normal-vector difference\n\n"
       << "| property | thesis | target (half) |";
    for (const ValidationRun& run : r.runs) md << ' ' << run.label << " |";
    md << "\n|---|---|---|";
    for (std::size_t i = 0; i < r.runs.size(); ++i) md << "---|";
    md << "\n";
    struct Row { const char* name; double thesis; double (*get)(const eval::RetargetMetrics&); };
    const Row rows[] = {
        {"left arm normal", 0.103, [](const eval::RetargetMetrics& m) { return m.left_wrist.arm_normal.difference.rms(); }},
        {"right arm normal", 0.136, [](const eval::RetargetMetrics& m) { return m.right_wrist.arm_normal.difference.rms(); }},
        {"chest normal", 0.110, [](const eval::RetargetMetrics& m) { return m.chest.difference.rms(); }},
        {"head normal", 0.284, [](const eval::RetargetMetrics& m) { return m.head.difference.rms(); }}};
    for (const Row& row : rows) {
        md << "| " << row.name << " | " << fixed(row.thesis, 3) << " | " << fixed(row.thesis / 2, 3) << " |";
        for (const ValidationRun& run : r.runs) md << ' ' << fixed(row.get(run.summary.metrics), 4) << " |";
        md << "\n";
    }
    for (const ValidationRun& run : r.runs) {
        if (run.joints.frames == 0) continue;
        md << "\n## Joint RMS against the take's own angles (thesis table 3.2), " << run.label << "\n\n"
           << "| segment | dof | thesis | mimic |\n|---|---|---|---|\n";
        const char* axes[3] = {"x", "y", "z"};
        for (int k = 0; k < 3; ++k)
            md << "| waist frame | " << axes[k] << " position | " << fixed(kThesisWaistM[k], 3) << " m | "
               << fixed(run.joints.waist_position_rms_m[std::size_t(k)], 4) << " m |\n";
        const char* angles[3] = {"roll", "pitch", "yaw"};
        for (int k = 0; k < 3; ++k)
            md << "| waist frame | " << angles[k] << " | " << fixed(kThesisWaistDeg[k], 2) << " deg | "
               << fixed(run.joints.waist_rpy_rms_deg[std::size_t(k)], 2) << " deg |\n";
        for (std::size_t k = 0; k < run.joints.left_arm_rms_deg.size(); ++k) {
            const std::string thesis = k < kThesisLeftArmDeg.size() ? fixed(kThesisLeftArmDeg[k], 2) + " deg (joint " + std::to_string(k) + ")" : "";
            md << "| left arm | " << run.joints.left_arm_rms_deg[k].first << " | " << thesis << " | "
               << fixed(run.joints.left_arm_rms_deg[k].second, 2) << " deg |\n";
        }
        md << "| all joints | " << run.joints.joint_rms_deg.size() << " angles | | "
           << fixed(run.joints.all_joints_rms_deg, 2) << " deg |\n\n"
           << "The thesis's left arm has 5 joints (shoulder z, y, x; elbow y; wrist z); the character has the\n"
           << "skeleton's 3 rotations per joint, so rows correspond by position, not one to one. Joint angles\n"
           << "are not what the method preserves (the HN properties are), as the thesis says of its table 3.2.\n"
           << "The waist frame is compared after removing the constant yaw and shift between the floor frame\n"
           << "and the take's frame (" << fixed(run.joints.alignment_yaw_deg, 2) << " deg).\n";
    }
    return md.str();
}

}  // namespace

ValidationResult validate_character(const std::string& skeleton_take, const ValidationOptions& options,
                                    const std::filesystem::path& out_dir) {
    ValidationResult result;
    result.input = skeleton_take;
    result.marker_set = options.marker_set;
    SkeletonTake take = read_skeleton(skeleton_take);
    drop_tpose_frame(take);
    if (options.max_frames > 0 && options.max_frames < take.frame_count()) take = skeleton_frames(take, 0, options.max_frames);
    const hn::SkeletonMap skeleton = hn::map_skeleton(take);

    hn::SynthOptions synth;
    synth.noise_mm = options.noise_mm;
    pipeline::RetargetOptions retarget_options = options.retarget;
    // The validation asks how closely the method can reproduce the take, so each frame iterates
    // while any level still improves (stall ratio 1) with the solver's default damping. The
    // robot pipeline's faster rule (a level that removed less than half its error is done,
    // lighter damping: src/retarget/frame_solver.hpp) stops the characters' arms, chest and head
    // early where their joints sit at the take's ranges: measured on 01_01 (600 frames) the
    // proportioned head 0.142 instead of 0.031, on Boxing_Toes (800 frames, ranges + 90 deg) the
    // original head 1.85 instead of 0.020. It costs 4x the time (11 s instead of 2.5 s there).
    retarget_options.ik.stall_ratio = 1.0;
    retarget_options.ik.solver = ik::SolverSettings{};
    // The chest, waist and head tasks in the thesis's own form, V_target x V (with its past-90-deg
    // branch, src/ik/tasks.hpp), as in the experiment of its chapter 3 that this reproduces. The
    // robot pipeline's angle error (src/retarget/direction_task.hpp) gives, on the proportioned
    // Boxing_Toes (800 frames, ranges + 90 deg), chest / head 0.36 / 0.62 instead of 0.20 / 0.135
    // (the merged tree); on 01_01 both forms are within the target.
    retarget_options.ik.cross_product_directions = true;
    retarget_options.ik.limit_wrist_reach = options.limit_wrist_reach;
    hn::HumanOptions& human = retarget_options.human;
    const bool joint_points = options.marker_set == kJointPointsMarkerSet;
    if (joint_points) {
        // The skeleton's joint centres as markers (src/hn/skeleton_hn.hpp): exact, so no cleaning.
        human.profile = hn::skeleton_joint_profile();
        if (options.noise_mm <= 0) human.cleaning.fill_gaps = false, human.cleaning.low_pass = false;
    } else if (human.marker_set.empty() && !human.profile) {
        human.marker_set = options.marker_set;
    }
    const MarkerTake markers = hn::synthesize_markers(
        take, skeleton, joint_points ? joint_point_placement() : hn::find_marker_placement(options.marker_set), synth);
    const std::string markers_file = (out_dir / "markers.trc").string();
    write_trc(markers, markers_file);
    result.frames = int(markers.frame_count());

    // The human side once beforehand, unscaled, for what the characters need from it: the standing
    // frames and the floor's forward (the HN model's neutral posture, which the character's head,
    // chest and waist axes must share) and the performer's height. Retargeting onto the take's own
    // skeleton, the markers are not scaled (target height = performer height: scale 1): the
    // trunk and head of both characters are the performer's.
    hn::HumanOptions unscaled = human;
    unscaled.calibration.target_height_m = 0.0;
    const hn::HumanTake measured = hn::build_human_take(read_marker_file(markers_file), unscaled);
    const hn::FloorCalibration& floor = measured.calibration;
    if (human.calibration.target_height_m <= 0) human.calibration.target_height_m = floor.performer_height_m;

    struct Variant { const char* label; double arm, leg; };
    const Variant variants[2] = {{"original", 1.0, 1.0}, {"proportioned", options.arm_scale, options.leg_scale}};
    for (const Variant& v : variants) {
        ValidationRun run;
        run.label = v.label;
        run.arm_scale = v.arm;
        run.leg_scale = v.leg;
        run.folder = out_dir / v.label;
        std::filesystem::create_directories(run.folder);
        CharacterOptions co;
        co.name = std::string("character_") + v.label;
        co.arm_scale = v.arm;
        co.leg_scale = v.leg;
        co.limit_margin_deg = options.limit_margin_deg;
        if (retarget_options.human.hn.neutral_calibration) {
            co.neutral_begin = floor.stand_begin;
            co.neutral_end = floor.stand_end;
            co.neutral_forward = floor.rotation.transpose() * Eigen::Vector3d::UnitX();
        }
        const SkeletonCharacter ch = build_skeleton_character(take, skeleton, co);
        if (result.character_height_m == 0.0) result.character_height_m = ch.height_m;
        write_text(run.folder / "character.urdf", ch.urdf);
        write_text(run.folder / "character.map.json", ch.map_json);
        const retarget::RobotSetup setup = retarget::load_robot_setup(
            (run.folder / "character.urdf").string(), (run.folder / "character.map.json").string(), options.stack);
        run.summary = pipeline::retarget_take(markers_file, setup, retarget_options, run.folder);
        if (v.arm == 1.0 && v.leg == 1.0)
            run.joints = compare_with_reference(ch, character_motion(take, ch), read_motion_csv((run.folder / "motion.csv").string()));
        result.runs.push_back(std::move(run));
    }

    nlohmann::json doc = {{"input", skeleton_take},
                          {"frames", result.frames},
                          {"character_height_m", result.character_height_m},
                          {"marker_set", options.marker_set},
                          {"thesis", {{"table_3_3", {{"left_arm_normal", 0.103}, {"right_arm_normal", 0.136}, {"chest_normal", 0.110}, {"head_normal", 0.284}}}}},
                          {"runs", nlohmann::json::array()}};
    for (const ValidationRun& run : result.runs) doc["runs"].push_back(run_json(run));
    write_text(out_dir / "validation.json", doc.dump(2) + "\n");
    write_text(out_dir / "validation.md", report_md(result));
    return result;
}

}  // namespace mimic::character
