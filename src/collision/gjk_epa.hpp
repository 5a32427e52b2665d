// Penetration depth of two convex shapes given only by their support mappings: GJK decides whether
// they intersect (Gilbert, Johnson, Keerthi, IEEE J. Robotics and Automation 4(2), 1988), and when
// they do, EPA expands GJK's simplex inside the Minkowski difference A - B to the boundary point
// nearest the origin, whose distance is the penetration depth (van den Bergen, "Proximity Queries
// and Penetration Depth Computation on 3D Game Objects", GDC 2001). Used for the pairs without a
// closed form (cylinders, capsule-box). Fixed-size buffers on the stack: no allocation.
#pragma once

#include "src/collision/convex_shape.hpp"

namespace mimic::collision {

struct GjkEpaOptions {
    double tolerance = 1e-6;  // m: EPA stops when the support point improves the bound by less
    int max_gjk_iterations = 64;
    int max_epa_iterations = 96;
    // gjk_closest_points: stops when |v| is within this of the distance (m). Exact after finitely
    // many steps for polytopes; for cylinders the bound shrinks geometrically.
    double distance_tolerance = 1e-12;
    int max_distance_iterations = 128;
};

// The separation of two shapes that do not overlap: the closest points of each (world).
struct ClosestPoints {
    double distance = 0.0;
    Eigen::Vector3d point_a = Eigen::Vector3d::Zero(), point_b = Eigen::Vector3d::Zero();
};

// The penetration of two overlapping shapes: translating b by depth * normal separates them
// (the shortest such translation), and point_b = point_a - depth * normal (the deepest points).
struct PenetrationWitness {
    double depth = 0.0;
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    Eigen::Vector3d point_a = Eigen::Vector3d::Zero(), point_b = Eigen::Vector3d::Zero();
};

// Penetration depth of a and b, each grown by margin / 2 (> 0 when they overlap by more than the
// tolerance; 0 when they are apart or touch). The depth is a lower bound within `tolerance` when EPA
// converges, and EPA's best lower bound when it runs out of iterations.
double gjk_epa_depth(const ConvexShape& a, const ConvexShape& b, double margin, const GjkEpaOptions& options = {});

// GJK as a distance query: true and the closest points when a and b are apart, false when they
// overlap or touch (distance below about 1e-12 m). Allocation-free.
// `direction`, when given, is where the search starts (a guess of point_b - point_a, such as the
// last answer for the same pair: GJK then needs a few iterations instead of 10 to 35 on cylinders).
bool gjk_closest_points(const ConvexShape& a, const ConvexShape& b, ClosestPoints& out, const GjkEpaOptions& options = {},
                        const Eigen::Vector3d* direction = nullptr);

// GJK then EPA with witness points: true when a and b overlap (depth > 0 within EPA's tolerance).
// The witness points come from the barycentric coordinates of EPA's nearest face.
bool gjk_epa_penetration(const ConvexShape& a, const ConvexShape& b, PenetrationWitness& out,
                         const GjkEpaOptions& options = {});

// GJK alone: whether a and b (grown by margin / 2 each) overlap.
bool gjk_intersect(const ConvexShape& a, const ConvexShape& b, double margin, const GjkEpaOptions& options = {});

}  // namespace mimic::collision
