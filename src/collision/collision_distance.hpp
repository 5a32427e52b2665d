// CollisionDistance: the signed distances between the collision proxies of the tested link pairs
// that are near each other, their witness points and normals, and each distance's Jacobian row:
// what an inequality level "distance >= margin" of the IK needs (Kanoun, Lamiraux, Wieber,
// "Kinematic control of redundant manipulators: generalizing the task-priority framework to
// inequality task", IEEE T-RO 27(4), 2011, sec. V; the distance gradient of Faverjon and Tournassoud,
// ICRA 1987).
//
//   mimic::collision::CollisionDistance distances(checker);          // once, from a checker prototype
//   mimic::robot::forward_kinematics(model, data, q);                // per iterate
//   mimic::robot::compute_joint_jacobians(model, data);
//   for (const mimic::collision::PairDistance& p : distances.compute(data)) {
//       distances.jacobian_row(model, data, p, row);              // row: 1 x nv
//       // p.distance + row * dv >= margin
//   }
//
// The pairs are the checker's tested pairs (allowed_pairs.hpp): the same proxies and the same rules,
// so a posture is free for the checker exactly when every distance here is >= 0 (up to EPA's 1e-6 m).
// A link pair's distance is the smallest over its shape pairs, with the witness points of that shape
// pair. compute() and jacobian_row() allocate nothing; one object per thread.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "src/collision/collision_model.hpp"
#include "src/collision/convex_shape.hpp"
#include "src/collision/self_collision.hpp"
#include "src/robot/robot_data.hpp"
#include "src/robot/robot_model.hpp"

namespace mimic::collision {

// The signed distance of two placed shapes. normal is unit, from a towards b, and
// distance = normal . (point_b - point_a) in every case:
//  - apart: distance > 0, point_a and point_b the closest points, normal = (point_b - point_a) / distance;
//  - overlapping: distance = -depth (the shortest translation of b along normal that separates
//    them), point_a the point of a deepest inside b, point_b the point of b deepest inside a.
struct ShapeDistance {
    double distance = 0.0;
    Eigen::Vector3d point_a = Eigen::Vector3d::Zero(), point_b = Eigen::Vector3d::Zero();
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

// Spheres and capsules among themselves: closest points of the core segments (Ericson, Real-Time
// Collision Detection, 2005, sec. 5.1.9), exact. Otherwise GJK on the cores (a sphere's centre, a
// capsule's segment, boxes and cylinders as they are) minus the radii while the cores are apart,
// and EPA with witness points on the whole shapes once they overlap (gjk_epa.hpp).
// `normal_hint`, when given, starts GJK's search there (the last normal of the same pair).
void shape_distance(const ConvexShape& a, const ConvexShape& b, ShapeDistance& out,
                    const Eigen::Vector3d* normal_hint = nullptr);

struct PairDistance {
    int pair = -1;                 // index in SelfCollisionChecker::tested_pairs()
    int link_a = -1, link_b = -1;  // indices in CollisionModel::links (link_a < link_b)
    int body_a = 0, body_b = 0;    // RobotModel bodies that carry the two links
    double distance = 0.0;         // m, signed: < 0 is the penetration depth
    Eigen::Vector3d point_a = Eigen::Vector3d::Zero(), point_b = Eigen::Vector3d::Zero();  // witness points, world
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, world, from link a towards link b
};

struct CollisionDistanceOptions {
    // Pairs whose distance is below this are returned (m); the bounding spheres skip the others.
    double activation_m = 0.05;
};

class CollisionDistance {
public:
    // Takes the proxies and the tested pairs of `checker` (a prototype; not referenced afterwards).
    // Throws std::invalid_argument unless activation_m is finite and > 0.
    explicit CollisionDistance(const SelfCollisionChecker& checker, CollisionDistanceOptions options = {});

    // After robot::forward_kinematics(model, data, q) with the checker's model: every tested link
    // pair whose distance is below activation_m, in tested_pairs() order. The reference stays valid
    // until the next compute().
    const std::vector<PairDistance>& compute(const robot::RobotData& data);

    // d(distance)/dv (1 x nv, v of robot_model.hpp): normal^T (J_p(point_b on body_b) -
    // J_p(point_a on body_a)), the points held fixed on their bodies. Needs
    // robot::compute_joint_jacobians(model, data) at the q of compute() (throws std::logic_error
    // otherwise, std::invalid_argument when row has not nv columns). `row` may be a row of a
    // column-major matrix (any inner stride): jacobian_row(model, data, p, J.row(k)).
    using RowRef = Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>>;
    static void jacobian_row(const robot::RobotModel& model, const robot::RobotData& data, const PairDistance& pair,
                             RowRef row);

    const std::vector<PairDistance>& active() const { return active_; }
    const CollisionModel& collision_model() const { return collision_; }
    double activation_m() const { return options_.activation_m; }

private:
    CollisionDistanceOptions options_;
    CollisionModel collision_;
    std::vector<LinkPair> tested_;
    std::vector<SelfCollisionChecker::ShapePair> shape_pairs_;
    std::vector<double> bound_;        // per shape: bounding radius
    std::vector<ConvexShape> world_;   // per shape, placed (per-call buffer)
    std::vector<PairDistance> best_;   // per tested pair (per-call buffer)
    std::vector<Eigen::Vector3d> last_normal_;  // per shape pair: GJK's warm start (zero: none yet)
    std::vector<PairDistance> active_;  // capacity: every tested pair
};

}  // namespace mimic::collision
