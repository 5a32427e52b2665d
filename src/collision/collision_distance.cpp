#include "src/collision/collision_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "src/collision/closed_forms.hpp"
#include "src/collision/gjk_epa.hpp"

namespace mimic::collision {
namespace {

using V = Eigen::Vector3d;

bool round(const ConvexShape& s) { return s.kind == ShapeKind::Sphere || s.kind == ShapeKind::Capsule; }

// A sphere or capsule is its core (centre, segment) grown by its radius; boxes and cylinders are
// their own cores. The distance of two shapes is that of their cores minus the radii for as long as
// the cores are apart, overlap included: A - B is then (core A - core B) grown by ra + rb.
double rounding(const ConvexShape& s) { return round(s) ? s.radius : 0.0; }

ConvexShape core_of(const ConvexShape& s) {
    ConvexShape c = s;
    if (round(s)) c.radius = 0.0;
    return c;
}

// Any unit direction from a to b, for the degenerate cases where the witness points coincide.
V fallback_normal(const ConvexShape& a, const ConvexShape& b) {
    const V d = b.p - a.p;
    const double n = d.norm();
    return n > 1e-12 ? V(d / n) : V::UnitZ();
}

// A lower bound on the distance of shape s to any shape inside the ball (centre, radius): the ball's
// distance from s's bounding sphere, and for a box from the box itself (Ericson sec. 5.1.3, the
// closest point of an OBB). A box's bounding sphere is loose (the chest box's reaches 0.25 m from its
// centre), and this skips most of the GJK calls a box would otherwise cost.
double distance_lower_bound(const ConvexShape& s, double s_bound, const V& centre, double radius) {
    const double spheres = (s.p - centre).norm() - s_bound - radius;
    if (s.kind != ShapeKind::Box) return spheres;
    const V local = s.R.transpose() * (centre - s.p);
    const V outside = local - local.cwiseMax(-s.half_extents).cwiseMin(s.half_extents);
    return std::max(spheres, outside.norm() - radius);
}

// Writes out from core witness points ca, cb at core distance dc (> 0) and the two radii.
void from_cores(const V& ca, const V& cb, double dc, double ra, double rb, const V& n, ShapeDistance& out) {
    out.distance = dc - ra - rb;
    out.normal = n;
    out.point_a = ca + ra * n;
    out.point_b = cb - rb * n;
}

}  // namespace

void shape_distance(const ConvexShape& a, const ConvexShape& b, ShapeDistance& out, const V* normal_hint) {
    const double ra = rounding(a), rb = rounding(b);
    if (round(a) && round(b)) {
        V pa, qa, pb, qb, ca, cb;
        core_segment(a, pa, qa);
        core_segment(b, pb, qb);
        const double dc = std::sqrt(segment_segment_closest(pa, qa, pb, qb, ca, cb));
        from_cores(ca, cb, dc, ra, rb, dc > 1e-12 ? V((cb - ca) / dc) : fallback_normal(a, b), out);
        return;
    }
    ClosestPoints cores;
    if (gjk_closest_points(core_of(a), core_of(b), cores, GjkEpaOptions{}, normal_hint) && cores.distance > 1e-9) {
        from_cores(cores.point_a, cores.point_b, cores.distance, ra, rb,
                   (cores.point_b - cores.point_a) / cores.distance, out);
        return;
    }
    PenetrationWitness deep;
    if (gjk_epa_penetration(a, b, deep)) {
        out.distance = -deep.depth;
        out.normal = deep.normal;
        out.point_a = deep.point_a;
        out.point_b = deep.point_b;
        return;
    }
    // Cores touching and the shapes not overlapping beyond EPA's tolerance (or EPA's tetrahedron
    // flat): in contact, near 0. Along the centres' line, the points where each shape faces the
    // other, and the gap between their support planes (a lower bound of the distance) as distance.
    out.normal = fallback_normal(a, b);
    out.point_a = support(a, out.normal);
    out.point_b = support(b, -out.normal);
    out.distance = out.normal.dot(out.point_b - out.point_a);
}

CollisionDistance::CollisionDistance(const SelfCollisionChecker& checker, CollisionDistanceOptions options)
    : options_(options),
      collision_(checker.collision_model()),
      tested_(checker.tested_pairs()),
      shape_pairs_(checker.shape_pairs()) {
    if (!std::isfinite(options_.activation_m) || !(options_.activation_m > 0.0))
        throw std::invalid_argument("CollisionDistance: activation_m must be finite and > 0");
    world_.resize(collision_.shapes.size());
    bound_.resize(collision_.shapes.size());
    for (std::size_t i = 0; i < collision_.shapes.size(); ++i) bound_[i] = collision_.shapes[i].shape.bounding_radius();
    best_.resize(tested_.size());
    for (std::size_t k = 0; k < tested_.size(); ++k) {
        PairDistance& p = best_[k];
        p.pair = static_cast<int>(k);
        p.link_a = tested_[k].a;
        p.link_b = tested_[k].b;
        p.body_a = collision_.links[static_cast<std::size_t>(p.link_a)].body;
        p.body_b = collision_.links[static_cast<std::size_t>(p.link_b)].body;
    }
    active_.reserve(tested_.size());
    last_normal_.assign(shape_pairs_.size(), V::Zero());
}

const std::vector<PairDistance>& CollisionDistance::compute(const robot::RobotData& data) {
    for (std::size_t i = 0; i < collision_.shapes.size(); ++i) {
        const LinkShape& s = collision_.shapes[i];
        place(s, data.oMf[static_cast<std::size_t>(s.frame)], world_[i]);
    }
    for (PairDistance& p : best_) p.distance = std::numeric_limits<double>::infinity();
    const double activation = options_.activation_m;
    ShapeDistance d;
    for (std::size_t k = 0; k < shape_pairs_.size(); ++k) {
        const SelfCollisionChecker::ShapePair& sp = shape_pairs_[k];
        const auto ia = static_cast<std::size_t>(sp.a), ib = static_cast<std::size_t>(sp.b);
        const double reach = bound_[ia] + bound_[ib] + activation;
        if ((world_[ia].p - world_[ib].p).squaredNorm() > reach * reach) continue;  // bounding spheres apart
        if (distance_lower_bound(world_[ia], bound_[ia], world_[ib].p, bound_[ib]) >= activation ||
            distance_lower_bound(world_[ib], bound_[ib], world_[ia].p, bound_[ia]) >= activation)
            continue;
        // Warm start from this pair's last normal: an IK iterate, or the next frame, moves the
        // shapes little, and GJK then stops after a few steps.
        shape_distance(world_[ia], world_[ib], d, &last_normal_[k]);
        last_normal_[k] = d.normal;
        PairDistance& p = best_[static_cast<std::size_t>(sp.pair)];
        if (d.distance >= p.distance) continue;
        p.distance = d.distance;
        p.point_a = d.point_a;
        p.point_b = d.point_b;
        p.normal = d.normal;
    }
    active_.clear();
    for (const PairDistance& p : best_)
        if (p.distance < activation) active_.push_back(p);  // capacity reserved: no allocation
    return active_;
}

void CollisionDistance::jacobian_row(const robot::RobotModel& model, const robot::RobotData& data,
                                     const PairDistance& pair, RowRef row) {
    if (!data.jacobians_valid)
        throw std::logic_error("CollisionDistance::jacobian_row: call compute_joint_jacobians at this q first");
    if (row.size() != model.nv) throw std::invalid_argument("CollisionDistance::jacobian_row: row must have nv columns");
    row.setZero();
    const V& n = pair.normal;
    // A point P fixed on a body moves with v_O + w x P (data.J's columns are at the world origin),
    // and n . (w x P) = w . (P x n): one dot product per column of the body's support.
    const auto add = [&](int body, const V& point, double sign) {
        const V pxn = point.cross(n);
        const auto column = [&](int k) {
            row[k] += sign * (n.dot(data.J.col(k).head<3>()) + pxn.dot(data.J.col(k).tail<3>()));
        };
        for (int i = body; i > 0; i = model.bodies[static_cast<std::size_t>(i)].parent)
            column(model.bodies[static_cast<std::size_t>(i)].iv);
        for (int k = 0; k < 6; ++k) column(k);
    };
    add(pair.body_b, pair.point_b, 1.0);
    add(pair.body_a, pair.point_a, -1.0);
}

}  // namespace mimic::collision
