#include "src/collision/closed_forms.hpp"

#include <algorithm>
#include <limits>

namespace mimic::collision {

void core_segment(const ConvexShape& s, Eigen::Vector3d& p, Eigen::Vector3d& q) {
    const Eigen::Vector3d half = s.kind == ShapeKind::Capsule ? Eigen::Vector3d(s.half_length * s.axis())
                                                              : Eigen::Vector3d::Zero();
    p = s.p - half;
    q = s.p + half;
}

double segment_segment_distance2(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                                 const Eigen::Vector3d& q2) {
    Eigen::Vector3d c1, c2;
    return segment_segment_closest(p1, q1, p2, q2, c1, c2);
}

double segment_segment_closest(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                               const Eigen::Vector3d& q2, Eigen::Vector3d& c1, Eigen::Vector3d& c2) {
    constexpr double kEps = 1e-18;
    const Eigen::Vector3d d1 = q1 - p1;
    const Eigen::Vector3d d2 = q2 - p2;
    const Eigen::Vector3d r = p1 - p2;
    const double a = d1.squaredNorm();
    const double e = d2.squaredNorm();
    const double f = d2.dot(r);
    double s = 0.0;
    double t = 0.0;
    if (a <= kEps && e <= kEps) {
        c1 = p1, c2 = p2;
        return r.squaredNorm();
    }
    if (a <= kEps) {
        t = std::clamp(f / e, 0.0, 1.0);
    } else {
        const double c = d1.dot(r);
        if (e <= kEps) {
            s = std::clamp(-c / a, 0.0, 1.0);
        } else {
            const double b = d1.dot(d2);
            const double denom = a * e - b * b;  // >= 0; 0 when parallel: any s, take 0
            s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0.0) {
                t = 0.0;
                s = std::clamp(-c / a, 0.0, 1.0);
            } else if (t > 1.0) {
                t = 1.0;
                s = std::clamp((b - c) / a, 0.0, 1.0);
            }
        }
    }
    c1 = p1 + d1 * s;
    c2 = p2 + d2 * t;
    return (c1 - c2).squaredNorm();
}

double round_round_depth(const ConvexShape& a, const ConvexShape& b, double margin) {
    Eigen::Vector3d pa, qa, pb, qb;
    core_segment(a, pa, qa);
    core_segment(b, pb, qb);
    return a.radius + b.radius + margin - std::sqrt(segment_segment_distance2(pa, qa, pb, qb));
}

double sphere_box_depth(const ConvexShape& sphere, const ConvexShape& box, double margin) {
    const Eigen::Vector3d local = box.R.transpose() * (sphere.p - box.p);
    const Eigen::Vector3d clamped = local.cwiseMax(-box.half_extents).cwiseMin(box.half_extents);
    const double r = sphere.radius + margin;
    if (clamped != local) return r - (local - clamped).norm();
    // Centre inside the box: leave through the nearest face.
    return r + (box.half_extents - local.cwiseAbs()).minCoeff();
}

double box_box_depth(const ConvexShape& a, const ConvexShape& b, double margin) {
    // Everything in a's frame: C = b's axes in a's frame, t = b's centre.
    const Eigen::Matrix3d C = a.R.transpose() * b.R;
    const Eigen::Vector3d t = a.R.transpose() * (b.p - a.p);
    const Eigen::Vector3d& ea = a.half_extents;
    const Eigen::Vector3d& eb = b.half_extents;
    double depth = std::numeric_limits<double>::infinity();
    const auto axis = [&](const Eigen::Vector3d& L) {  // L in a's frame
        const double len = L.norm();
        if (len < 1e-9) return;  // parallel edges: the face axes cover this case
        const Eigen::Vector3d n = L / len;
        const double ra = ea.dot(n.cwiseAbs());
        const double rb = eb.dot((C.transpose() * n).cwiseAbs());
        depth = std::min(depth, ra + rb + margin - std::abs(t.dot(n)));
    };
    for (int i = 0; i < 3; ++i) axis(Eigen::Vector3d::Unit(i));
    for (int j = 0; j < 3; ++j) axis(C.col(j));
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) axis(Eigen::Vector3d::Unit(i).cross(C.col(j)));
    return depth;
}

}  // namespace mimic::collision
