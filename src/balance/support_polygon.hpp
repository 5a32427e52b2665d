// The support polygon of the feet on the floor: the convex hull of the sole rectangles' corners
// (both feet down, as in feet-fixed retargeting), and the signed distance of a point to it
// (positive inside: the ZMP stability margin; negative outside: how far out).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace mimic::balance {

// Convex hull, counter-clockwise, by Andrew's monotone chain (collinear points dropped).
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> points);

// Signed distance from p to the boundary of the convex, counter-clockwise polygon: the smallest
// distance to an edge, positive inside, negative outside. -inf for fewer than 3 vertices.
double signed_distance_to_polygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

}  // namespace mimic::balance
