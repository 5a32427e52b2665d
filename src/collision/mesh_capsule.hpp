// A capsule fitted to a collision mesh: the convex proxy self-collision uses for <mesh> geometry.
//
// Axis: the principal axis of the vertex cloud (largest eigenvalue of its covariance). Centre line:
// through the middle of the vertices' extent across the axis. Radius: the largest distance of a
// vertex from that line, so every vertex is inside (conservative: the proxy can only be bigger than
// the mesh's convex hull across the axis). Segment: the shortest one whose capsule still covers every
// vertex (a vertex at distance rho from the line and t along it is covered when it lies within
// sqrt(r^2 - rho^2) of the segment's end).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace mimic::collision {

struct CapsuleFit {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // mesh frame
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   // unit, mesh frame
    double half_length = 0.0;
    double radius = 0.0;
};

// Fits the capsule to points (at least one). Throws std::invalid_argument on an empty or non-finite cloud.
CapsuleFit fit_capsule(const std::vector<Eigen::Vector3d>& points);

// The box along the mesh's own axes that covers every vertex, for plates (below).
struct BoxFit {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // mesh frame, axes those of the mesh
    Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
    // A plate: the shortest extent under half the middle one (the G1's logo, 3 cm thick and 15 cm
    // across: 0.20). A capsule around a plate is as thick as the plate is wide.
    bool is_plate() const;
};
BoxFit fit_box(const std::vector<Eigen::Vector3d>& points);

// Every vertex of a mesh file (STL, DAE, OBJ... through assimp), node transforms applied, times
// `scale` per axis. Throws FormatError "FILE: problem" when assimp cannot read it or it has no vertex.
std::vector<Eigen::Vector3d> load_mesh_vertices(const std::string& path, const Eigen::Vector3d& scale);

}  // namespace mimic::collision
