#include "src/retarget/task_stack.hpp"

#include <array>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "formats/format_error.hpp"
#include "src/core/embedded_samples.hpp"
#include "src/core/json_fields.hpp"

namespace mimic::retarget {

namespace {

struct TargetInfo {
    std::string_view name;
    std::string_view type;
    int rows;
};

constexpr std::array<TargetInfo, std::size_t(TargetKind::count)> kTargets{{
    {"left_foot", "pose", 6},
    {"right_foot", "pose", 6},
    {"com", "com_ground", 2},
    {"head_position", "position", 3},
    {"left_wrist", "pose", 6},
    {"right_wrist", "pose", 6},
    {"chest", "orientation_vector", 3},
    {"waist", "orientation_vector", 3},
    {"head", "orientation_vector", 3},
    {"posture", "posture", 0},
}};

const TargetInfo& info(TargetKind kind) { return kTargets[std::size_t(kind)]; }

std::string target_list() {
    std::string out;
    for (const auto& t : kTargets) out += (out.empty() ? "" : ", ") + std::string(t.name);
    return out;
}

TaskSpec read_task(const JsonField& task) {
    task.require_object("an object {\"type\": ..., \"target\": ...}");
    task.allow_only({"type", "target", "gain", "weight", "weights"});
    const JsonField target = task.at("target", "a target name");
    const std::string name = target.string("a target name");
    TaskSpec spec;
    bool found = false;
    for (std::size_t k = 0; k < kTargets.size(); ++k) {
        if (kTargets[k].name == name) spec.target = TargetKind(k), found = true;
    }
    if (!found) target.fail("one of " + target_list());
    const JsonField type = task.at("type", "a task type");
    const std::string type_name = type.string("a task type");
    const bool direction = info(spec.target).type == "orientation_vector";
    spec.heading = direction && type_name == "heading";
    if (type_name != info(spec.target).type && !spec.heading)
        type.fail("'" + std::string(info(spec.target).type) + "'" + (direction ? " or 'heading'" : "") +
                  " (the type of target '" + name + "')");
    if (const auto g = task.find("gain")) {
        spec.gain = g->number(1e-6, 1.0, "a gain in (0, 1]");
    }
    if (const auto w = task.find("weight")) spec.weight = w->number(1e-9, 1e9, "a positive weight");
    if (const auto w = task.find("weights")) {
        const int rows = spec.heading ? 1 : info(spec.target).rows;
        if (spec.target == TargetKind::posture) w->fail("no 'weights' for the posture (use 'weight')");
        const std::string form = "a list of " + std::to_string(rows) + " positive weights (one per row)";
        if (!w->json().is_array() || int(w->json().size()) != rows) w->fail(form);
        for (std::size_t r = 0; r < w->json().size(); ++r)
            spec.weights.push_back(JsonField(w->file(), w->key() + "." + std::to_string(r), w->json()[r])
                                       .number(1e-9, 1e9, "a positive weight"));
    }
    return spec;
}

}  // namespace

std::string_view target_name(TargetKind kind) { return info(kind).name; }
std::string_view target_task_type(TargetKind kind) { return info(kind).type; }
int target_rows(TargetKind kind, int joints) { return kind == TargetKind::posture ? joints : info(kind).rows; }

int TaskStack::total_rows(int joints) const {
    int n = 0;
    for (const auto& level : levels)
        for (const auto& t : level) n += target_rows(t.target, joints);
    return n;
}

bool TaskStack::heading(TargetKind kind) const {
    for (const auto& level : levels)
        for (const auto& t : level)
            if (t.target == kind) return t.heading;
    return false;
}

bool TaskStack::has(TargetKind kind) const {
    for (const auto& level : levels)
        for (const auto& t : level)
            if (t.target == kind) return true;
    return false;
}

TaskStack parse_task_stack(const nlohmann::json& document, const std::string& path) {
    const JsonField root(path, "", document);
    root.require_object("a task stack object {\"levels\": [...]}");
    root.allow_only({"name", "levels"});
    TaskStack stack;
    stack.file = path;
    if (const auto n = root.find("name")) stack.name = n->string("a stack name");
    const JsonField levels = root.at("levels", "a list of levels");
    if (!levels.json().is_array() || levels.json().empty()) levels.fail("a non-empty list of levels");
    std::array<bool, std::size_t(TargetKind::count)> used{};
    for (std::size_t l = 0; l < levels.json().size(); ++l) {
        const JsonField level(path, levels.key() + "." + std::to_string(l), levels.json()[l]);
        level.require_object("an object {\"tasks\": [...]}");
        level.allow_only({"tasks"});
        const JsonField tasks = level.at("tasks", "a list of tasks");
        if (!tasks.json().is_array() || tasks.json().empty()) tasks.fail("a non-empty list of tasks");
        std::vector<TaskSpec> specs;
        for (std::size_t t = 0; t < tasks.json().size(); ++t) {
            const JsonField task(path, tasks.key() + "." + std::to_string(t), tasks.json()[t]);
            TaskSpec spec = read_task(task);
            if (used[std::size_t(spec.target)]) task.at("target", "").fail("a target not used by an earlier task");
            used[std::size_t(spec.target)] = true;
            specs.push_back(spec);
        }
        stack.levels.push_back(std::move(specs));
    }
    return stack;
}

TaskStack read_task_stack(const std::string& path) { return parse_task_stack(read_json_file(path), path); }

TaskStack builtin_task_stack(const std::string& name) {
    std::string_view text;
    if (!embedded_sample("stacks/" + name + ".json", text))
        throw FormatError(name, "no built-in task stack of that name (built in: feet_fixed, stepping, head_first, thesis_8_levels, character)");
    const std::string path = "samples/stacks/" + name + ".json";
    return parse_task_stack(parse_json_text(std::string(text), path), path);
}

}  // namespace mimic::retarget
