#include "src/collision/allowed_pairs.hpp"

#include <algorithm>

#include "src/collision/penetration.hpp"

namespace mimic::collision {

std::vector<LinkPair> classify_link_pairs(const robot::RobotModel& model, const CollisionModel& collision,
                                          const std::vector<ConvexShape>& reference_world, double clearance) {
    const int nl = static_cast<int>(collision.links.size());
    // Adjacency skips bodies without shapes: HRP-2's head pitch link hangs from the chest through a
    // shapeless yaw link, and the two are as adjacent as parent and child (MoveIt's setup assistant
    // treats such links the same way).
    std::vector<char> shaped(model.bodies.size(), 0);
    for (const auto& link : collision.links) shaped[static_cast<std::size_t>(link.body)] = 1;
    auto shaped_parent = [&](int body) {
        int p = model.bodies[static_cast<std::size_t>(body)].parent;
        while (p >= 0 && !shaped[static_cast<std::size_t>(p)]) p = model.bodies[static_cast<std::size_t>(p)].parent;
        return p;
    };
    std::vector<LinkPair> pairs;
    for (int a = 0; a < nl; ++a) {
        for (int b = a + 1; b < nl; ++b) {
            LinkPair pair{a, b, PairRule::Tested, 0.0};
            const int ba = collision.links[static_cast<std::size_t>(a)].body;
            const int bb = collision.links[static_cast<std::size_t>(b)].body;
            const int pa = shaped_parent(ba);
            const int pb = shaped_parent(bb);
            if (ba == bb || pa == bb || pb == ba) {
                pair.rule = PairRule::Adjacent;
            } else {
                double depth = 0.0;
                for (std::size_t i = 0; i < collision.shapes.size(); ++i) {
                    if (collision.shapes[i].link != a) continue;
                    for (std::size_t j = 0; j < collision.shapes.size(); ++j) {
                        if (collision.shapes[j].link != b) continue;
                        depth = std::max(depth, penetration_depth(reference_world[i], reference_world[j], clearance));
                    }
                }
                pair.reference_depth = depth;
                if (depth > 0.0) pair.rule = PairRule::InContactAtReference;
            }
            pairs.push_back(pair);
        }
    }
    return pairs;
}

}  // namespace mimic::collision
