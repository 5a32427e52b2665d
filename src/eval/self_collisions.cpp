#include "src/eval/self_collisions.hpp"

#include <cstdio>

namespace mimic::eval {

SelfCollisionCount count_self_collisions(int frame_count, const std::function<bool(int frame)>& colliding) {
    SelfCollisionCount out;
    if (!colliding) return out;
    out.checked = true;
    for (int i = 0; i < frame_count; ++i) {
        if (!colliding(i)) continue;
        if (out.frames++ == 0) out.first_frame = i;
    }
    return out;
}

std::string describe_self_collisions(const SelfCollisionCount& c, int frame_count) {
    if (!c.checked) return "not checked: " + c.reason;
    std::string out = std::to_string(c.frames) + " of " + std::to_string(frame_count) + " frames";
    if (c.frames > 0) {
        char depth[64];
        std::snprintf(depth, sizeof depth, " %.1f mm at frame %d)", 1e3 * c.max_depth_m, c.deepest_frame);
        out += " (first " + std::to_string(c.first_frame);
        out += c.deepest_pair.empty() ? std::string(")") : "; deepest " + c.deepest_pair + depth;
    }
    if (!c.links_not_checked.empty()) {
        out += "; links not checked (no collision proxy):";
        for (std::size_t k = 0; k < c.links_not_checked.size(); ++k) out += (k ? ", " : " ") + c.links_not_checked[k];
    }
    return out;
}

}  // namespace mimic::eval
