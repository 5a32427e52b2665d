// Self-collision count of a motion: how many frames a per-frame predicate calls colliding. The
// predicate is the self-collision checker's verdict for frame i (link penetration from the collision
// shapes); without one the count is reported as not checked.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace mimic::eval {

struct SelfCollisionCount {
    // false when nothing could be checked: the robot has no collision element, or none gave a proxy
    // (every mesh missing), or no link pair is left to test. `reason` then says which; a count of 0
    // would claim a check that did not happen.
    bool checked = false;
    std::string reason;
    // Links whose collision geometry (some or all of it) has no proxy, when checked is true anyway.
    std::vector<std::string> links_not_checked;
    int frames = 0;        // frames with link penetration
    int first_frame = -1;  // first of them, -1 when none
    // Deepest penetration over the take and its link pair, when the checker reports depths.
    double max_depth_m = 0.0;
    std::string deepest_pair;  // "LINK_A / LINK_B"
    int deepest_frame = -1;
};

SelfCollisionCount count_self_collisions(int frame_count, const std::function<bool(int frame)>& colliding);

// One line for people (the command's summary, report.md): "12 of 1854 frames (first 40; deepest
// WAIST / CHEST_LINK1 18.3 mm at frame 500)", "0 of 1854 frames", or "not checked: REASON"; the links
// not checked follow when there are some.
std::string describe_self_collisions(const SelfCollisionCount& c, int frame_count);

}  // namespace mimic::eval
