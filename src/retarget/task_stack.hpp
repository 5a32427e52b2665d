// TaskStack: the prioritized stack of tasks as data (DESIGN.md "TaskStack"; the built-in
// samples/stacks/feet_fixed.json is the thesis's 8-level stack, REFERENCE section 3). Each level
// holds one or more tasks; a task names its target, and the target fixes the task's type:
//   left_foot, right_foot      pose (6D)            held at the starting posture (feet fixed)
//   com                        com_ground (x, y)    the CoM anticipation model (eq. 4.15)
//   head_position              position             P_h
//   left_wrist, right_wrist    pose (6D)            P_lh/P_rh with R = [N x V, N, V] (eq. 4.14)
//   chest, waist, head         orientation_vector   N_c, V_w, V_h
//                              or heading (1 row)   the horizontal direction only
//   posture                    posture (one row per joint)  the starting posture: at the lowest
//                              priority it settles the joints no task needs (hands, redundant
//                              arm and leg motions) instead of letting them drift or chatter
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace mimic::retarget {

enum class TargetKind { left_foot, right_foot, com, head_position, left_wrist, right_wrist, chest, waist, head, posture, count };

std::string_view target_name(TargetKind kind);
// "pose", "com_ground", "position" or "orientation_vector".
std::string_view target_task_type(TargetKind kind);
// Rows the task puts in its level at most (6, 2, 3 or 3; the posture: the robot's joint count; a
// heading puts 1).
int target_rows(TargetKind kind, int joints);

struct TaskSpec {
    TargetKind target = TargetKind::com;
    double gain = 1.0;    // fraction of the error removed per iteration, (0, 1]
    double weight = 1.0;  // weight of every row of the task, > 0
    // Per-row weights (target_rows entries; not for the posture) instead of `weight`, e.g. [1, 1, 1, 0.01, 0.01, 0.01]
    // for a pose whose position matters more than its rotation; empty: `weight` on every row.
    std::vector<double> weights;
    // chest, waist, head: "type": "heading" compares the horizontal direction only (1 row,
    // HeadingTask), for a target that is projected on the floor (the HN waist_forward).
    bool heading = false;
};

struct TaskStack {
    std::string file;  // for messages
    std::string name;
    std::vector<std::vector<TaskSpec>> levels;  // highest priority first

    int total_rows(int joints) const;
    // True when some level has a task with this target.
    bool has(TargetKind kind) const;
    // True when the task with this target is a heading (TaskSpec::heading).
    bool heading(TargetKind kind) const;
};

// Reads and checks a stack file: FormatError "FILE: key 'levels.2.tasks.0.target': expected ..."
// naming the first problem (unknown target, a type that does not match it, a target used twice,
// gain outside (0, 1], weights of the wrong length, no levels).
TaskStack read_task_stack(const std::string& path);
TaskStack parse_task_stack(const nlohmann::json& document, const std::string& path);
// The built-in stack `name` (samples/stacks/<name>.json, compiled in): "feet_fixed".
TaskStack builtin_task_stack(const std::string& name);

}  // namespace mimic::retarget
