#include "src/collision/penetration.hpp"

#include "src/collision/closed_forms.hpp"
#include "src/collision/gjk_epa.hpp"

namespace mimic::collision {
namespace {

bool round(const ConvexShape& s) { return s.kind == ShapeKind::Sphere || s.kind == ShapeKind::Capsule; }

}  // namespace

double penetration_depth(const ConvexShape& a, const ConvexShape& b, double margin) {
    if (round(a) && round(b)) return round_round_depth(a, b, margin);
    if (a.kind == ShapeKind::Sphere && b.kind == ShapeKind::Box) return sphere_box_depth(a, b, margin);
    if (a.kind == ShapeKind::Box && b.kind == ShapeKind::Sphere) return sphere_box_depth(b, a, margin);
    if (a.kind == ShapeKind::Box && b.kind == ShapeKind::Box) return box_box_depth(a, b, margin);
    return gjk_epa_depth(a, b, margin);
}

}  // namespace mimic::collision
