// Support polygon of two sole rectangles and the signed ZMP margin.
#include <gtest/gtest.h>

#include "src/balance/support_polygon.hpp"

namespace {

using mimic::balance::convex_hull;
using mimic::balance::signed_distance_to_polygon;
using V = Eigen::Vector2d;

// Two 0.24 x 0.136 m soles, centres at y = +-0.095 (HRP-2's half-sitting stance).
std::vector<V> two_soles() {
    std::vector<V> corners;
    for (double cy : {0.095, -0.095})
        for (double sx : {-0.12, 0.12})
            for (double sy : {-0.068, 0.068}) corners.emplace_back(sx, cy + sy);
    return convex_hull(corners);
}

TEST(SupportPolygon, HullOfTwoSolesIsTheirBoundingRectangle) {
    const auto hull = two_soles();
    ASSERT_EQ(hull.size(), 4u);  // inner corners and collinear edge points dropped
    double area = 0;
    for (std::size_t i = 0; i < hull.size(); ++i) {
        const V& a = hull[i];
        const V& b = hull[(i + 1) % hull.size()];
        area += a.x() * b.y() - a.y() * b.x();
    }
    EXPECT_NEAR(area / 2, 0.24 * (0.19 + 0.136), 1e-12);  // counter-clockwise: positive area
}

TEST(SupportPolygon, SignedDistanceInsideAndOutside) {
    const auto hull = two_soles();
    EXPECT_NEAR(signed_distance_to_polygon(hull, V(0, 0)), 0.12, 1e-12);           // nearest: front/back edge
    EXPECT_NEAR(signed_distance_to_polygon(hull, V(0, 0.15)), 0.163 - 0.15, 1e-12);  // near the left edge
    EXPECT_NEAR(signed_distance_to_polygon(hull, V(0.17, 0)), -0.05, 1e-12);         // 5 cm in front
    EXPECT_NEAR(signed_distance_to_polygon(hull, V(0.15, 0.203)), -0.05, 1e-12);     // off a corner: 3-4-5
}

TEST(SupportPolygon, DegeneratePolygonHasNoInside) {
    EXPECT_LT(signed_distance_to_polygon({V(0, 0), V(1, 0)}, V(0.5, 0)), -1e300);
}

}  // namespace
