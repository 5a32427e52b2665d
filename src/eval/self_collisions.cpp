#include "src/eval/self_collisions.hpp"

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

}  // namespace mimic::eval
