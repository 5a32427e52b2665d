#include "src/batch/retarget_job.hpp"

#include <cstdio>
#include <utility>

#include "formats/capture_file.hpp"
#include "src/batch/folder_profile.hpp"

namespace mimic::batch {

namespace {

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

// The feet-fixed check's verdicts as short words for the summary CSV (the sentences are in each
// take's metrics.json and report.md): travel, fast_hands, velocity_limit, joined by ';'.
std::string feet_fixed_issues(const eval::FeetFixedCheck& c) {
    std::string out;
    for (const auto& [on, word] : {std::pair{c.feet_travel, "travel"}, std::pair{c.hands_fast, "fast_hands"},
                                   std::pair{c.joints_at_velocity_limit, "velocity_limit"}})
        if (on) out += (out.empty() ? "" : ";") + std::string(word);
    return out;
}

}  // namespace

BatchJob make_retarget_job(std::shared_ptr<const retarget::RobotSetup> setup, const pipeline::RetargetOptions& options) {
    BatchJob job;
    job.name = "retarget";
    char alpha_beta[96];
    std::snprintf(alpha_beta, sizeof alpha_beta, ", alpha %.6g, beta %.6g, iterations %d", options.com.alpha,
                  options.com.beta, options.ik.max_iterations);
    job.config = "robot " + setup->robot + " (" + setup->map_origin + "), stack " + setup->stack.name +
                 ", marker set " + (options.human.marker_set.empty() ? "chosen per take (markerset.json beside it first)" : options.human.marker_set) +
                 (options.human.subject.empty() ? "" : ", subject " + options.human.subject) +
                 alpha_beta + ", mode " + pipeline::balance_mode_name(options.mode) + ", " +
                 capture::describe_cleaning(options.human.cleaning);
    job.columns = {"head_rms_m",         "com_rms_m",         "left_wrist_rms_m", "right_wrist_rms_m",
                   "chest_rms_deg",      "waist_rms_deg",     "head_rms_deg",     "joint_position_violations",
                   "joint_velocity_violations", "zmp_inside_fraction", "self_collision_frames",
                   "feet_fixed_suitable", "feet_fixed_issues", "mode",              "steps"};
    job.accepts = [](const std::filesystem::path& f) { return has_marker_extension(f.string()); };
    job.run = [setup, options](const std::string& input, const std::filesystem::path& folder) {
        pipeline::RetargetOptions take_options = options;
        take_options.human = options_for_take(options.human, input);
        const pipeline::RetargetSummary s = pipeline::retarget_take(input, *setup, take_options, folder);
        const eval::RetargetMetrics& m = s.metrics;
        TakeOutcome o;
        o.frames = std::size_t(s.frames);
        o.seconds = s.duration_s;
        for (const auto& n : m.notes) o.message += (o.message.empty() ? "" : "; ") + n;
        o.values = {number(m.head_position.norm.rms()),
                    number(m.com.norm.rms()),
                    number(m.left_wrist.position.norm.rms()),
                    number(m.right_wrist.position.norm.rms()),
                    number(m.chest.angle_deg.rms()),
                    number(m.waist.angle_deg.rms()),
                    number(m.head.angle_deg.rms()),
                    std::to_string(m.violations.joint_position),
                    std::to_string(m.violations.joint_velocity),
                    number(m.zmp_inside_fraction()),
                    m.self_collisions.checked ? std::to_string(m.self_collisions.frames) : std::string(),
                    m.feet_fixed.suitable() ? "1" : "0",
                    feet_fixed_issues(m.feet_fixed),
                    m.stepping.mode,
                    std::to_string(m.stepping.steps)};
        return o;
    };
    return job;
}

}  // namespace mimic::batch
