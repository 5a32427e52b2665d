// SelfCollisionChecker: per frame, the deepest penetration between the collision proxies of two
// links of the robot that may not touch (allowed_pairs.hpp), for issue 5's `self_collisions` metric.
//
// Built once per robot (loads and fits the meshes, classifies the pairs at the reference posture);
// check() is then allocation-free and reads only data.oMf, so it must follow
// robot::forward_kinematics(model, data, q). One checker per thread (it owns its buffers).
//
// Depths are the length of the shortest translation separating the two proxies (m). With
// margin_m > 0, proxies closer than the margin also count: each shape is grown by margin_m / 2 and
// depths are those of the grown shapes.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "src/collision/allowed_pairs.hpp"
#include "src/collision/collision_model.hpp"
#include "src/robot/robot_data.hpp"
#include "src/robot/robot_model.hpp"

namespace mimic::collision {

struct SelfCollisionOptions {
    double margin_m = 0.0;
    // Link pairs closer than margin_m + this at the reference posture count as in contact there and
    // are not tested: proxies that touch exactly at a joint (hrp2's hip cylinders at zero) would
    // otherwise collide at the slightest motion.
    double reference_clearance_m = 1e-3;
};

struct SelfCollisionResult {
    bool colliding = false;
    double max_depth_m = 0.0;    // deepest penetration over the tested pairs (0 when none)
    std::string link_a, link_b;  // the pair with that depth ("" when none)
    int pairs_in_contact = 0;    // tested link pairs with a penetration > 0
};

class SelfCollisionChecker {
public:
    // Two shapes of a tested link pair.
    struct ShapePair {
        int a, b;  // indices in collision_model().shapes, a's link before b's
        int pair;  // index in tested_pairs()
    };

    // reference_q: a posture (size model.nq) in which the robot is known not to collide with itself;
    // link pairs that overlap there are not tested. Throws FormatError on a wrong-sized q.
    SelfCollisionChecker(const robot::RobotModel& model, const Eigen::VectorXd& reference_q,
                         SelfCollisionOptions options = {});

    // After robot::forward_kinematics(model, data, q) with the model given to the constructor.
    const SelfCollisionResult& check(const robot::RobotData& data);

    // Penetration depth of tested pair k in the last check() (<= 0 when apart).
    double pair_depth(int k) const { return pair_depth_[static_cast<std::size_t>(k)]; }

    const CollisionModel& collision_model() const { return collision_; }
    const std::vector<LinkPair>& link_pairs() const { return pairs_; }  // every pair, classified
    const std::vector<LinkPair>& tested_pairs() const { return tested_; }
    // (link, link) names of the tested pairs, in tested_pairs() order.
    std::vector<std::pair<std::string, std::string>> tested_pair_names() const;
    // Missing or unreadable meshes (each names its link).
    const std::vector<std::string>& warnings() const { return collision_.warnings; }
    const SelfCollisionResult& last() const { return result_; }

    // Every shape pair of the tested link pairs (what check() tests, and CollisionDistance).
    const std::vector<ShapePair>& shape_pairs() const { return shape_pairs_; }

private:
    void place_all(const robot::RobotData& data);

    SelfCollisionOptions options_;
    CollisionModel collision_;
    std::vector<LinkPair> pairs_;
    std::vector<LinkPair> tested_;
    std::vector<ShapePair> shape_pairs_;
    std::vector<double> bound_;               // per shape: bounding radius (broad phase)
    std::vector<ConvexShape> world_;          // per shape, placed (per-frame buffer)
    std::vector<double> pair_depth_;          // per tested pair (per-frame buffer)
    SelfCollisionResult result_;
};

}  // namespace mimic::collision
