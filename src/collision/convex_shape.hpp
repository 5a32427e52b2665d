// ConvexShape: the convex proxies self-collision is tested on, placed in the world, and their support
// mappings (the farthest point in a direction), which GJK/EPA need.
//
// Every shape has its own frame (R, p in the world); capsules and cylinders have their axis along the
// frame's z, as URDF cylinders do. A capsule is the set of points within `radius` of the segment
// p +- half_length z; a cylinder is flat-ended (URDF <cylinder>): radius, total length 2 half_length.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()

namespace mimic::collision {

enum class ShapeKind { Sphere, Capsule, Box, Cylinder };

struct ConvexShape {
    ShapeKind kind = ShapeKind::Sphere;
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // world <- shape rotation
    Eigen::Vector3d p = Eigen::Vector3d::Zero();      // centre, world
    Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  // box
    double radius = 0.0;       // sphere, capsule, cylinder
    double half_length = 0.0;  // capsule (segment), cylinder

    Eigen::Vector3d axis() const { return R.col(2); }
    // Radius of a sphere about p that contains the shape (the broad phase).
    double bounding_radius() const {
        switch (kind) {
            case ShapeKind::Sphere: return radius;
            case ShapeKind::Capsule: return half_length + radius;
            case ShapeKind::Box: return half_extents.norm();
            case ShapeKind::Cylinder: return std::hypot(half_length, radius);
        }
        return 0.0;
    }
};

// The point of `s`, grown by `inflate` (Minkowski sum with a ball), farthest along d (d != 0).
inline Eigen::Vector3d support(const ConvexShape& s, const Eigen::Vector3d& d, double inflate = 0.0) {
    const double norm = d.norm();
    const Eigen::Vector3d n = norm > 0.0 ? Eigen::Vector3d(d / norm) : Eigen::Vector3d::UnitZ();
    Eigen::Vector3d out = s.p + inflate * n;
    switch (s.kind) {
        case ShapeKind::Sphere:
            out += s.radius * n;
            break;
        case ShapeKind::Capsule: {
            const Eigen::Vector3d a = s.axis();
            out += (a.dot(n) >= 0.0 ? s.half_length : -s.half_length) * a + s.radius * n;
            break;
        }
        case ShapeKind::Box: {
            const Eigen::Vector3d local = s.R.transpose() * n;
            for (int k = 0; k < 3; ++k) out += (local[k] >= 0.0 ? s.half_extents[k] : -s.half_extents[k]) * s.R.col(k);
            break;
        }
        case ShapeKind::Cylinder: {
            // In the cylinder's frame, so that the rim offset has no axial part at all: n - (a.n) a
            // computed in the world keeps a rounding residue along a, which the division by a small
            // radial norm (n nearly axial, a face-on contact) blows up to 1e-8 m off the rim.
            const Eigen::Vector3d local = s.R.transpose() * n;
            out += (local.z() >= 0.0 ? s.half_length : -s.half_length) * s.R.col(2);
            const double rn = std::hypot(local.x(), local.y());
            if (rn > 1e-12) out += (s.radius / rn) * (local.x() * s.R.col(0) + local.y() * s.R.col(1));
            break;
        }
    }
    return out;
}

}  // namespace mimic::collision
