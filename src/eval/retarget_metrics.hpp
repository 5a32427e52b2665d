// The evaluation of one retargeted take (issue 5; REFERENCE sections 10 and 11), as written to
// metrics.json: task-space RMS against the stack's targets (thesis table 4.1), the normal-vector
// differences of table 3.3, joint limit violations, the multi-body ZMP against the support
// polygon, self-collisions, the solver's effort and the speed.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "src/eval/feet_fixed_check.hpp"
#include "src/eval/limit_violations.hpp"
#include "src/eval/motion_smoothness.hpp"
#include "src/eval/self_collisions.hpp"
#include "src/eval/tracking_error.hpp"

namespace mimic::eval {

struct WristMetrics {
    PositionRms position;             // all frames
    PositionRms reachable;            // frames whose target the arm alone reaches, joints in range
    PositionRms unreachable;          // the others (src/retarget/arm_reach.hpp)
    DirectionRms arm_normal;          // N of eq. 4.14 against the link's arm_normal axis
    RmsAccumulator orientation_deg;   // whole rotation error of the 6D task
    double arm_length_m = 0.0;
    int beyond_arm_length_frames = 0;  // targets further from the shoulder than the arm's length
};

// How the feet were planned (the balance plan, src/balance/balance_plan.hpp).
struct SteppingMetrics {
    std::string mode = "feet-fixed";  // "feet-fixed" or "stepping"
    int steps = 0;                    // swings of either foot
    int footprints = 0;               // stances of either foot (the starting ones included)
    int footprints_adjusted = 0;      // moved or turned to meet the robot's step limits
};

// The robot's soles against the plan's contacts (the achieved foot poses with the map's soles).
struct FeetMetrics {
    int stances = 0;                 // contact intervals of either foot
    double slide_max_m = 0;          // largest horizontal motion of a sole centre within one stance
    double penetration_max_m = 0;    // deepest sole corner below the floor (z = 0), any frame
    double stance_float_max_m = 0;   // highest sole above the floor while the plan has it in contact
    double landing_speed_max_m_s = 0;  // sole speed over the last frame before each landing
    int landings = 0;
};

struct RetargetMetrics {
    std::string robot, input;
    // What the run used, for the report's header (motion.json's provenance holds them too, so
    // metrics.json leaves them out): the URDF read, where the map came from, the stack's file, and
    // whether the stack's waist task is a heading.
    std::string urdf, map_origin, stack_file;
    bool waist_heading = false;
    int frames = 0;
    double rate_hz = 0.0, duration_s = 0.0;

    PositionRms com;  // z unused
    PositionRms head_position;
    WristMetrics left_wrist, right_wrist;
    DirectionRms head, chest, waist;
    // The chest and head over the frames whose target their own joints can reach from the solved
    // posture, joints in range (src/retarget/direction_reach.hpp): what the stack could have met.
    DirectionRms head_in_range, chest_in_range;
    // Largest error over the frames (m or deg).
    double worst_com_m = 0, worst_head_m = 0, worst_left_wrist_m = 0, worst_right_wrist_m = 0;
    double worst_head_deg = 0, worst_chest_deg = 0, worst_waist_deg = 0;

    LimitViolations violations;
    MotionSmoothness smoothness;  // reversals, chatter, accelerations (src/eval/motion_smoothness.hpp)
    int zmp_frames = 0;           // frames where the ZMP is defined (vertical ground force >= 10% of the weight)
    int zmp_unloaded_frames = 0;  // frames where it is not: the motion would lift the feet off (or pull)
    int zmp_inside_frames = 0;
    double zmp_min_margin_m = 0;  // signed distance to the support polygon edge, worst frame
    int zmp_worst_frame = -1;
    // The median margin: on a take whose joints run at their velocity limits the worst frames lie
    // metres outside even with the feet loaded (the finite-difference accelerations are huge), so
    // the minimum alone does not say how the take balances.
    double zmp_median_margin_m = 0;
    // The cart-table ZMP of the planned CoM, p = c - (z_c / g) c'' (REFERENCE section 6), against
    // the plan's ZMP reference: how well the CoM plan realises it (RMS over the frames, m).
    double zmp_reference_tracking_rms_m = 0;
    SteppingMetrics stepping;
    FeetMetrics feet;
    SelfCollisionCount self_collisions;
    FeetFixedCheck feet_fixed;    // does the take suit feet-fixed retargeting, and if not why

    // The IK's joint acceleration bound: "robot" (each joint's effort / inertia), "option" (one
    // value for every joint) or "none"; its smallest, median and largest value over the bounded
    // joints (rad/s^2) and how many joints are bounded.
    std::string acceleration_bound = "none";
    double acceleration_bound_min = 0, acceleration_bound_median = 0, acceleration_bound_max = 0;
    int acceleration_bounded_joints = 0;
    double iterations_mean = 0;
    int iterations_max = 0, frames_at_iteration_cap = 0, frames_not_converged = 0;
    int double_support_frames = 0, single_support_frames = 0;
    int held_head_position = 0, held_left_wrist = 0, held_right_wrist = 0, held_chest = 0, held_waist = 0, held_head = 0;
    int non_finite_frames = 0;   // frames whose solution was not finite and was replaced (should be 0)

    double frames_per_second = 0;     // whole pipeline (read, clean, HN, IK, evaluation)
    double human_seconds = 0, ik_seconds = 0, evaluation_seconds = 0;
    double ik_us_median = 0, ik_us_p99 = 0;
    std::vector<std::string> notes;

    double zmp_inside_fraction() const { return zmp_frames > 0 ? double(zmp_inside_frames) / zmp_frames : 0.0; }
};

nlohmann::json metrics_to_json(const RetargetMetrics& m);

}  // namespace mimic::eval
