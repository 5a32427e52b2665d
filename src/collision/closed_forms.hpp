// Closed-form penetration depths for the pairs that have one: spheres and capsules among themselves
// (point/segment distances), sphere-box (closest point), box-box (separating axes).
//
// Every function returns the penetration depth of the two shapes grown by `margin` in total: > 0 when
// they overlap (the length of the shortest translation that separates them), <= 0 otherwise (for
// the distance-based pairs it is minus the gap; for box-box only the sign is meaningful when apart).
#pragma once

#include "src/collision/convex_shape.hpp"

namespace mimic::collision {

// Closest points between segments p1 q1 and p2 q2 (Ericson, Real-Time Collision Detection, 2005,
// sec. 5.1.9); returns the squared distance.
double segment_segment_distance2(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                                 const Eigen::Vector3d& q2);

// The same, with the closest points c1 (on p1 q1) and c2 (on p2 q2).
double segment_segment_closest(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                               const Eigen::Vector3d& q2, Eigen::Vector3d& c1, Eigen::Vector3d& c2);

// A sphere or a capsule as its core segment p q (p = q for a sphere).
void core_segment(const ConvexShape& s, Eigen::Vector3d& p, Eigen::Vector3d& q);

// a and b are each a sphere or a capsule (a sphere is a capsule with a zero-length segment).
double round_round_depth(const ConvexShape& a, const ConvexShape& b, double margin);
// sphere against box.
double sphere_box_depth(const ConvexShape& sphere, const ConvexShape& box, double margin);
// Two oriented boxes: minimum overlap over the 15 separating axes (Gottschalk, Lin, Manocha, OBBTree,
// SIGGRAPH 1996; Ericson sec. 4.4.1). For polytopes the penetration depth is attained on one of
// these axes (face normals and edge-edge cross products), so this is exact.
double box_box_depth(const ConvexShape& a, const ConvexShape& b, double margin);

}  // namespace mimic::collision
