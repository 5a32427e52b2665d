// Fuzz target: any bytes as a task-stack file (`mimic retarget --stack FILE`). The JSON and stack
// parsers must accept the input or throw FormatError; a stack that comes back must be one the
// frame solver can build: at least one level, no empty level, gains in (0, 1], positive finite
// weights, per-row weights of the task's row count, each target at most once.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "formats/format_error.hpp"
#include "src/core/json_fields.hpp"
#include "src/retarget/task_stack.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace mimic::retarget;
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const TaskStack stack = parse_task_stack(mimic::parse_json_text(text, "fuzz.stack.json"), "fuzz.stack.json");
        if (stack.levels.empty()) std::abort();
        bool used[int(TargetKind::count)] = {};
        for (const auto& level : stack.levels) {
            if (level.empty()) std::abort();
            for (const TaskSpec& t : level) {
                const int k = int(t.target);
                if (k < 0 || k >= int(TargetKind::count) || used[k]) std::abort();
                used[k] = true;
                if (!(t.gain > 0.0 && t.gain <= 1.0)) std::abort();
                if (!(t.weight > 0.0) || !std::isfinite(t.weight)) std::abort();
                if (!t.weights.empty() && int(t.weights.size()) != target_rows(t.target, 30)) std::abort();
                for (const double w : t.weights)
                    if (!(w > 0.0) || !std::isfinite(w)) std::abort();
            }
        }
        if (stack.total_rows(30) <= 0) std::abort();
    } catch (const mimic::FormatError&) {
    }
    return 0;
}
