// Which link pairs self-collision tests: the analogue of MoveIt's allowed collision matrix
// (moveit_setup_assistant's "compute default collisions"), reduced to its two deterministic rules.
//
// A pair of links with proxies is skipped when
//  1. adjacent: both links are in the same body (joined only by fixed joints) or their bodies are
//     parent and child (one actuated joint between them): their proxies meet at the joint by design;
//  2. in contact (closer than `clearance`) at the reference posture (hrp2's half sitting, the zero posture of the Unitree
//     robots): a pair that already overlaps there overlaps by construction of the proxies (a capsule
//     around a hip motor housing and the pelvis), not because the motion is wrong.
// Every other pair is tested each frame. MoveIt also samples random postures to drop pairs that
// never collide; that only saves time and would make the set depend on the samples, so it is not done.
#pragma once

#include <vector>

#include "src/collision/collision_model.hpp"

namespace mimic::collision {

enum class PairRule { Tested, Adjacent, InContactAtReference };

struct LinkPair {
    int a = 0, b = 0;  // indices in CollisionModel::links, a < b
    PairRule rule = PairRule::Tested;
    double reference_depth = 0.0;  // penetration at the reference posture (m), when computed
};

// Every pair of links with proxies, classified. `reference_world` holds every shape of `collision`
// placed at the reference posture (same order as collision.shapes); pairs within `clearance` of each
// other there are InContactAtReference (reference_depth is then the depth of the shapes grown by it).
std::vector<LinkPair> classify_link_pairs(const robot::RobotModel& model, const CollisionModel& collision,
                                          const std::vector<ConvexShape>& reference_world, double clearance);

}  // namespace mimic::collision
