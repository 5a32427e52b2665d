// Self-collision count of a motion: how many frames a per-frame predicate calls colliding. The
// predicate is the self-collision checker's verdict for frame i (link penetration from the collision
// shapes); without one the count is reported as not checked.
#pragma once

#include <functional>
#include <string>

namespace mimic::eval {

struct SelfCollisionCount {
    bool checked = false;
    int frames = 0;        // frames with link penetration
    int first_frame = -1;  // first of them, -1 when none
    // Deepest penetration over the take and its link pair, when the checker reports depths.
    double max_depth_m = 0.0;
    std::string deepest_pair;  // "LINK_A / LINK_B"
    int deepest_frame = -1;
};

SelfCollisionCount count_self_collisions(int frame_count, const std::function<bool(int frame)>& colliding);

}  // namespace mimic::eval
