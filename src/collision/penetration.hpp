// Penetration depth of two placed convex shapes: closed forms where there is one (closed_forms.hpp),
// GJK/EPA otherwise (cylinders, capsule-box).
#pragma once

#include "src/collision/convex_shape.hpp"

namespace mimic::collision {

// > 0: the shapes grown by `margin` in total overlap by this much (the shortest separating
// translation); <= 0: they do not (the value is then only meaningful as a sign).
double penetration_depth(const ConvexShape& a, const ConvexShape& b, double margin = 0.0);

}  // namespace mimic::collision
