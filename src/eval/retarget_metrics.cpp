#include "src/eval/retarget_metrics.hpp"

#include <nlohmann/json.hpp>

namespace mimic::eval {

namespace {

using nlohmann::json;

json position(const PositionRms& p, bool with_z = true) {
    json j = {{"total", p.norm.rms()}, {"x", p.x.rms()}, {"y", p.y.rms()}};
    if (with_z) j["z"] = p.z.rms();
    j["frames"] = p.norm.count();
    return j;
}

json direction_deg(const DirectionRms& d) {
    // An HN orientation vector has no roll (REFERENCE section 2): roll is null, not zero.
    // total^2 = pitch^2 + yaw^2 (eval::direction_parts).
    return {{"total", d.angle_deg.rms()}, {"roll", nullptr}, {"pitch", d.pitch_deg.rms()}, {"yaw", d.yaw_deg.rms()},
            {"frames", d.angle_deg.count()}};
}

json direction_deg(const DirectionRms& all, const DirectionRms& in_range) {
    json j = direction_deg(all);
    j["in_range"] = direction_deg(in_range);
    return j;
}

json wrist(const WristMetrics& w) {
    json j = position(w.position);
    j["reachable"] = position(w.reachable);
    j["unreachable"] = position(w.unreachable);
    j["arm_length_m"] = w.arm_length_m;
    j["beyond_arm_length_frames"] = w.beyond_arm_length_frames;
    return j;
}

}  // namespace

json metrics_to_json(const RetargetMetrics& m) {
    json j;
    j["robot"] = m.robot;
    j["input"] = m.input;
    j["frames"] = m.frames;
    j["rate_hz"] = m.rate_hz;
    j["duration_s"] = m.duration_s;
    j["rms"] = {
        {"com_xy_m", position(m.com, false)},
        {"head_position_m", position(m.head_position)},
        {"left_wrist_position_m", wrist(m.left_wrist)},
        {"right_wrist_position_m", wrist(m.right_wrist)},
        {"left_wrist_orientation_deg", m.left_wrist.orientation_deg.rms()},
        {"right_wrist_orientation_deg", m.right_wrist.orientation_deg.rms()},
        {"head_orientation_deg", direction_deg(m.head, m.head_in_range)},
        {"chest_orientation_deg", direction_deg(m.chest, m.chest_in_range)},
        {"waist_orientation_deg", direction_deg(m.waist)},
        {"left_arm_normal", m.left_wrist.arm_normal.difference.rms()},
        {"right_arm_normal", m.right_wrist.arm_normal.difference.rms()},
        {"chest_normal", m.chest.difference.rms()},
        {"head_normal", m.head.difference.rms()},
        {"waist_normal", m.waist.difference.rms()},
    };
    j["worst"] = {{"com_xy_m", m.worst_com_m},           {"head_position_m", m.worst_head_m},
                  {"left_wrist_position_m", m.worst_left_wrist_m}, {"right_wrist_position_m", m.worst_right_wrist_m},
                  {"head_orientation_deg", m.worst_head_deg}, {"chest_orientation_deg", m.worst_chest_deg},
                  {"waist_orientation_deg", m.worst_waist_deg}};
    j["violations"] = {{"joint_position", m.violations.joint_position},
                       {"joint_velocity", m.violations.joint_velocity},
                       {"worst_position_excess", m.violations.worst_position_excess},
                       {"worst_velocity_ratio", m.violations.worst_velocity_ratio},
                       {"frames_at_velocity_limit", m.violations.frames_at_velocity_limit}};
    const MotionSmoothness& sm = m.smoothness;
    json worst_joints = json::array();
    for (std::size_t k = 0; k < sm.joints.size() && k < 5; ++k)
        worst_joints.push_back({{"joint", sm.joints[k].name},
                                {"reversals_per_s", sm.duration_s > 0 ? sm.joints[k].reversals / sm.duration_s : 0.0},
                                {"acceleration_p95_rad_s2", sm.joints[k].acceleration_p95},
                                {"acceleration_max_rad_s2", sm.joints[k].acceleration_max}});
    j["smoothness"] = {{"joint_reversals_per_s", sm.joint_reversals_per_s},
                       {"chatter_frames", sm.chatter_frames},
                       {"acceleration_p95_rad_s2", sm.acceleration_p95},
                       {"target_reversals_per_s", sm.target_reversals_per_s},
                       {"achieved_reversals_per_s", sm.achieved_reversals_per_s},
                       {"most_reversing_joints", worst_joints}};
    j["zmp"] = {{"inside_support_fraction", m.zmp_inside_fraction()},
                // null when no frame has a ZMP: 0 would read as "on the edge".
                {"min_margin_m", m.zmp_frames > 0 ? json(m.zmp_min_margin_m) : json(nullptr)},
                {"median_margin_m", m.zmp_frames > 0 ? json(m.zmp_median_margin_m) : json(nullptr)},
                {"worst_frame", m.zmp_worst_frame},
                {"frames_defined", m.zmp_frames},
                {"frames_unloaded", m.zmp_unloaded_frames},
                {"reference_tracking_rms_m", m.zmp_reference_tracking_rms_m}};
    j["stepping"] = {{"mode", m.stepping.mode},
                     {"steps", m.stepping.steps},
                     {"footprints", m.stepping.footprints},
                     {"footprints_adjusted", m.stepping.footprints_adjusted}};
    j["feet"] = {{"stances", m.feet.stances},
                 {"slide_max_m", m.feet.slide_max_m},
                 {"penetration_max_m", m.feet.penetration_max_m},
                 {"stance_float_max_m", m.feet.stance_float_max_m},
                 {"landings", m.feet.landings},
                 {"landing_speed_max_m_s", m.feet.landing_speed_max_m_s}};
    j["self_collisions"] = {{"checked", m.self_collisions.checked},
                            {"reason", m.self_collisions.checked ? json(nullptr) : json(m.self_collisions.reason)},
                            {"links_not_checked", m.self_collisions.links_not_checked},
                            {"frames", m.self_collisions.checked ? json(m.self_collisions.frames) : json(nullptr)},
                            {"first_frame", m.self_collisions.first_frame},
                            {"max_depth_m", m.self_collisions.max_depth_m},
                            {"deepest_pair", m.self_collisions.deepest_pair},
                            {"deepest_frame", m.self_collisions.deepest_frame}};
    const FeetFixedCheck& f = m.feet_fixed;
    j["feet_fixed"] = {{"suitable", f.suitable()},
                       {"reasons", f.reasons},
                       {"left_foot_travel_m", f.left_foot_travel_m},
                       {"right_foot_travel_m", f.right_foot_travel_m},
                       {"hand_speed_median_mps", f.hand_speed_median_mps},
                       {"hand_speed_p95_mps", f.hand_speed_p95_mps},
                       {"hand_speed_peak_mps", f.hand_speed_peak_mps},
                       {"fast_hand_fraction", f.fast_hand_fraction},
                       {"velocity_limit_fraction", f.velocity_limit_fraction}};
    j["ik"] = {{"iterations_mean", m.iterations_mean},
               {"iterations_max", m.iterations_max},
               {"frames_at_iteration_cap", m.frames_at_iteration_cap},
               {"frames_not_converged", m.frames_not_converged},
               {"non_finite_frames", m.non_finite_frames},
               {"acceleration_bound",
                {{"source", m.acceleration_bound},
                 {"joints", m.acceleration_bounded_joints},
                 {"min_rad_s2", m.acceleration_bound_min},
                 {"median_rad_s2", m.acceleration_bound_median},
                 {"max_rad_s2", m.acceleration_bound_max}}}};
    j["stance"] = {{"double_support_frames", m.double_support_frames}, {"single_support_frames", m.single_support_frames}};
    j["held_targets"] = {{"head_position", m.held_head_position}, {"left_wrist", m.held_left_wrist},
                         {"right_wrist", m.held_right_wrist},     {"chest", m.held_chest},
                         {"waist", m.held_waist},                 {"head", m.held_head}};
    j["timing"] = {{"frames_per_second", m.frames_per_second},
                   {"ik_us_per_frame_median", m.ik_us_median},
                   {"ik_us_per_frame_p99", m.ik_us_p99},
                   {"human_side_s", m.human_seconds},
                   {"ik_s", m.ik_seconds},
                   {"evaluation_s", m.evaluation_seconds}};
    j["notes"] = m.notes;
    return j;
}

}  // namespace mimic::eval
