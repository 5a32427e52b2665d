#include "src/collision/gjk_epa.hpp"

#include <array>
#include <limits>
#include <numbers>

namespace mimic::collision {
namespace {

using V = Eigen::Vector3d;

bool same_direction(const V& a, const V& b) { return a.dot(b) > 0.0; }

// A point of A - B with the point of A it came from (the point of B is a - w): EPA and the
// distance query turn barycentric coordinates on A - B into witness points on A and B with it.
struct Vertex {
    V w;  // support_A(d) - support_B(-d)
    V a;  // support_A(d)
};

// A - B grown by margin: support_{A-B}(d) = support_A(d) - support_B(-d).
struct MinkowskiDifference {
    const ConvexShape& a;
    const ConvexShape& b;
    double half_margin;
    Vertex operator()(const V& d) const {
        const V pa = support(a, d, half_margin);
        return Vertex{pa - support(b, -d, half_margin), pa};
    }
};

// GJK simplex, newest point first. p[k] is the Minkowski point, from[k] the vertex it belongs to.
struct Simplex {
    std::array<V, 4> p;
    std::array<Vertex, 4> from;
    int n = 0;
    void push_front(const Vertex& v) {
        for (int k = n; k > 0; --k) {
            p[static_cast<std::size_t>(k)] = p[static_cast<std::size_t>(k - 1)];
            from[static_cast<std::size_t>(k)] = from[static_cast<std::size_t>(k - 1)];
        }
        p[0] = v.w;
        from[0] = v;
        n = n < 4 ? n + 1 : 4;
    }
    // Keeps the vertices at indices i, j, k (in that order), taken from the current content.
    void keep(int i) { keep_n({i, 0, 0}, 1); }
    void keep(int i, int j) { keep_n({i, j, 0}, 2); }
    void keep(int i, int j, int k) { keep_n({i, j, k}, 3); }

private:
    void keep_n(std::array<int, 3> idx, int count) {
        const std::array<Vertex, 4> old = from;
        for (int m = 0; m < count; ++m) {
            from[static_cast<std::size_t>(m)] = old[static_cast<std::size_t>(idx[static_cast<std::size_t>(m)])];
            p[static_cast<std::size_t>(m)] = from[static_cast<std::size_t>(m)].w;
        }
        n = count;
    }
};

enum class Step { Continue, Encloses, OnSegment };

// The "do simplex" step of GJK in the Voronoi-region form (as in Ericson, sec. 9.5): keeps the
// feature of the simplex nearest the origin and sets the next search direction d.
Step line(Simplex& s, V& d) {
    const V a = s.p[0], b = s.p[1];
    const V ab = b - a, ao = -a;
    if (same_direction(ab, ao)) {
        const V c = ab.cross(ao);
        if (c.squaredNorm() <= 1e-20 * ab.squaredNorm() * ao.squaredNorm()) return Step::OnSegment;
        d = c.cross(ab);
    } else {
        s.keep(0);
        d = ao;
    }
    return Step::Continue;
}

Step triangle(Simplex& s, V& d) {
    const V a = s.p[0], b = s.p[1], c = s.p[2];
    const V ab = b - a, ac = c - a, ao = -a;
    const V abc = ab.cross(ac);
    if (same_direction(abc.cross(ac), ao)) {
        if (same_direction(ac, ao)) {
            s.keep(0, 2);
            return line(s, d);
        }
        s.keep(0, 1);
        return line(s, d);
    }
    if (same_direction(ab.cross(abc), ao)) {
        s.keep(0, 1);
        return line(s, d);
    }
    if (same_direction(abc, ao)) {
        d = abc;
    } else {
        s.keep(0, 2, 1);
        d = -abc;
    }
    return Step::Continue;
}

Step tetrahedron(Simplex& s, V& d) {
    const V a = s.p[0], b = s.p[1], c = s.p[2], e = s.p[3];
    const V ab = b - a, ac = c - a, ae = e - a, ao = -a;
    if (same_direction(ab.cross(ac), ao)) {
        s.keep(0, 1, 2);
        return triangle(s, d);
    }
    if (same_direction(ac.cross(ae), ao)) {
        s.keep(0, 2, 3);
        return triangle(s, d);
    }
    if (same_direction(ae.cross(ab), ao)) {
        s.keep(0, 3, 1);
        return triangle(s, d);
    }
    return Step::Encloses;
}

Step do_simplex(Simplex& s, V& d) {
    switch (s.n) {
        case 2: return line(s, d);
        case 3: return triangle(s, d);
        default: return tetrahedron(s, d);
    }
}

enum class GjkResult { Apart, Encloses, OnSegment };

GjkResult run_gjk(const MinkowskiDifference& support_ab, Simplex& s, const GjkEpaOptions& options) {
    V d = support_ab.a.p - support_ab.b.p;
    if (d.squaredNorm() < 1e-24) d = V::UnitX();
    s.n = 0;
    s.push_front(support_ab(d));
    d = -s.p[0];
    if (d.squaredNorm() < 1e-24) return GjkResult::Apart;  // a support point at the origin: touching
    for (int it = 0; it < options.max_gjk_iterations; ++it) {
        const Vertex w = support_ab(d);
        // w . d <= 0: the plane through the origin normal to d separates (or they only touch).
        if (w.w.dot(d) <= 1e-12 * d.norm()) return GjkResult::Apart;
        s.push_front(w);
        const Step step = do_simplex(s, d);
        if (step == Step::Encloses) return GjkResult::Encloses;
        if (step == Step::OnSegment) return GjkResult::OnSegment;
    }
    return GjkResult::Apart;  // no progress: at most touching
}

// Origin on segment s.p[0] s.p[1] of A - B: grow the simplex to a tetrahedron of A - B that has the
// origin on its boundary (the blow-up of libccd / van den Bergen). False when A - B is flat there.
bool blow_up_segment(const MinkowskiDifference& support_ab, Simplex& s) {
    const V a = s.p[0], b = s.p[1];
    const V ab = b - a;
    const double len2 = ab.squaredNorm();
    if (len2 < 1e-24) return false;
    int k = 0;
    for (int i = 1; i < 3; ++i)
        if (std::abs(ab[i]) < std::abs(ab[k])) k = i;
    const V e1 = ab.cross(V::Unit(k)).normalized();
    const V e2 = ab.normalized().cross(e1);
    for (int step = 0; step < 6; ++step) {
        const double angle = step * (std::numbers::pi / 3.0);
        const V dir = std::cos(angle) * e1 + std::sin(angle) * e2;
        const Vertex c = support_ab(dir);
        const V n = ab.cross(c.w - a);
        if (n.squaredNorm() < 1e-18 * len2) continue;
        const Vertex up = support_ab(n), down = support_ab(-n);
        const double du = std::abs(n.normalized().dot(up.w - a)), dd = std::abs(n.normalized().dot(down.w - a));
        if (std::max(du, dd) < 1e-9) return false;
        s.keep(0, 1);
        s.push_front(c);
        s.push_front(du >= dd ? up : down);
        return true;
    }
    return false;
}

struct Face {
    int a, b, c;
    V n;       // unit outward normal
    double d;  // distance of the face plane from the origin
};

// Barycentric coordinates of the projection of the origin on triangle (a, b, c), clamped into the
// triangle (Ericson sec. 3.4, by areas). Used where the projection lies in the triangle up to rounding.
Eigen::Vector3d barycentric_of_origin(const V& a, const V& b, const V& c) {
    const V v0 = b - a, v1 = c - a, v2 = -a;
    const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0), d21 = v2.dot(v1);
    const double denom = d00 * d11 - d01 * d01;
    if (!(std::abs(denom) > 1e-30)) return {1.0, 0.0, 0.0};
    Eigen::Vector3d l;
    l[1] = (d11 * d20 - d01 * d21) / denom;
    l[2] = (d00 * d21 - d01 * d20) / denom;
    l[0] = 1.0 - l[1] - l[2];
    l = l.cwiseMax(0.0);
    return l / l.sum();
}

// EPA on a tetrahedron of A - B that contains the origin (possibly on its boundary). Returns the
// depth; `witness`, when given, receives the nearest face's normal and the witness points.
double run_epa(const MinkowskiDifference& support_ab, const Simplex& s, const GjkEpaOptions& options,
               PenetrationWitness* witness) {
    constexpr int kMaxVertices = 128;
    constexpr int kMaxFaces = 256;
    std::array<Vertex, kMaxVertices> vertex;
    std::array<Face, kMaxFaces> face;
    std::array<std::array<int, 2>, 3 * kMaxFaces> edge;
    int nv = 4, nf = 0;
    for (int k = 0; k < 4; ++k) vertex[static_cast<std::size_t>(k)] = s.from[static_cast<std::size_t>(k)];
    const auto at = [&](int k) -> const V& { return vertex[static_cast<std::size_t>(k)].w; };
    const V inside = 0.25 * (at(0) + at(1) + at(2) + at(3));
    const auto make_face = [&](int a, int b, int c, bool orient) -> bool {
        const V& va = at(a);
        V n = (at(b) - va).cross(at(c) - va);
        const double len = n.norm();
        if (!(len > 1e-14)) return false;
        n /= len;
        if (orient && n.dot(va - inside) < 0.0) {
            n = -n;
            std::swap(b, c);
        }
        if (nf >= kMaxFaces) return false;
        face[static_cast<std::size_t>(nf++)] = Face{a, b, c, n, n.dot(va)};
        return true;
    };
    if (!make_face(0, 1, 2, true) || !make_face(0, 3, 1, true) || !make_face(0, 2, 3, true) ||
        !make_face(1, 3, 2, true))
        return 0.0;  // flat tetrahedron: A - B has no volume around the origin

    Face nearest = face[0];
    const auto finish = [&]() {
        if (witness == nullptr) return nearest.d;
        // The nearest boundary point of A - B is d n; its barycentric coordinates on the face give
        // the point of A (the vertices' A points), and B's is that minus d n (w = a - b).
        const Eigen::Vector3d l = barycentric_of_origin(at(nearest.a), at(nearest.b), at(nearest.c));
        witness->depth = nearest.d;
        witness->normal = nearest.n;
        witness->point_a = l[0] * vertex[static_cast<std::size_t>(nearest.a)].a +
                           l[1] * vertex[static_cast<std::size_t>(nearest.b)].a +
                           l[2] * vertex[static_cast<std::size_t>(nearest.c)].a;
        witness->point_b = witness->point_a - nearest.d * nearest.n;
        return nearest.d;
    };
    for (int it = 0; it < options.max_epa_iterations; ++it) {
        int closest = 0;
        for (int f = 1; f < nf; ++f)
            if (face[static_cast<std::size_t>(f)].d < face[static_cast<std::size_t>(closest)].d) closest = f;
        nearest = face[static_cast<std::size_t>(closest)];
        const Vertex w = support_ab(nearest.n);
        if (w.w.dot(nearest.n) - nearest.d < options.tolerance || nv >= kMaxVertices) return finish();
        const int iw = nv;
        vertex[static_cast<std::size_t>(nv++)] = w;
        // Remove every face w sees; the edges they do not share form the horizon.
        int ne = 0;
        int kept = 0;
        for (int f = 0; f < nf; ++f) {
            const Face& fc = face[static_cast<std::size_t>(f)];
            if (fc.n.dot(w.w - at(fc.a)) > 0.0) {
                const int corners[3][2] = {{fc.a, fc.b}, {fc.b, fc.c}, {fc.c, fc.a}};
                for (const auto& e : corners) {
                    int found = -1;
                    for (int k = 0; k < ne; ++k)
                        if (edge[static_cast<std::size_t>(k)][0] == e[1] && edge[static_cast<std::size_t>(k)][1] == e[0])
                            found = k;
                    if (found >= 0) {
                        edge[static_cast<std::size_t>(found)] = edge[static_cast<std::size_t>(--ne)];
                    } else if (ne < 3 * kMaxFaces) {
                        edge[static_cast<std::size_t>(ne++)] = {e[0], e[1]};
                    }
                }
            } else {
                face[static_cast<std::size_t>(kept++)] = fc;
            }
        }
        nf = kept;
        for (int k = 0; k < ne; ++k)
            make_face(edge[static_cast<std::size_t>(k)][0], edge[static_cast<std::size_t>(k)][1], iw, false);
        if (nf == 0) return finish();
    }
    return finish();
}

// Closest point to the origin of the simplex `s` (1 to 4 vertices), from Ericson's closest-point
// routines with the origin as the query point (sec. 5.1.2 segment, 5.1.5 triangle, 5.1.6
// tetrahedron). `s` is reduced to the vertices with a positive weight and `weight` holds them, so
// the point is sum weight[k] s.p[k]. Returns false when the origin lies inside the tetrahedron.
class ClosestOnSimplex {
public:
    bool operator()(Simplex& s, std::array<double, 4>& weight) {
        switch (s.n) {
            case 1: weight[0] = 1.0; return true;
            case 2: segment(s, 0, 1, weight); return true;
            case 3: triangle(s, 0, 1, 2, weight); return true;
            default: return tetrahedron(s, weight);
        }
    }

private:
    static void segment(Simplex& s, int i, int j, std::array<double, 4>& weight) {
        const V a = s.p[static_cast<std::size_t>(i)], ab = s.p[static_cast<std::size_t>(j)] - a;
        const double len2 = ab.squaredNorm();
        const double t = len2 > 0.0 ? -a.dot(ab) / len2 : 0.0;
        if (t <= 0.0) {
            s.keep(i);
            weight[0] = 1.0;
        } else if (t >= 1.0) {
            s.keep(j);
            weight[0] = 1.0;
        } else {
            s.keep(i, j);
            weight[0] = 1.0 - t, weight[1] = t;
        }
    }

    // Ericson's ClosestPtPointTriangle with p = 0: the Voronoi region of the origin decides.
    static void triangle(Simplex& s, int i, int j, int k, std::array<double, 4>& weight) {
        const V a = s.p[static_cast<std::size_t>(i)], b = s.p[static_cast<std::size_t>(j)],
                c = s.p[static_cast<std::size_t>(k)];
        const V ab = b - a, ac = c - a, ap = -a;
        const double d1 = ab.dot(ap), d2 = ac.dot(ap);
        if (d1 <= 0.0 && d2 <= 0.0) return keep1(s, i, weight);
        const V bp = -b;
        const double d3 = ab.dot(bp), d4 = ac.dot(bp);
        if (d3 >= 0.0 && d4 <= d3) return keep1(s, j, weight);
        const double vc = d1 * d4 - d3 * d2;
        if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return keep2(s, i, j, d1 / (d1 - d3), weight);
        const V cp = -c;
        const double d5 = ab.dot(cp), d6 = ac.dot(cp);
        if (d6 >= 0.0 && d5 <= d6) return keep1(s, k, weight);
        const double vb = d5 * d2 - d1 * d6;
        if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return keep2(s, i, k, d2 / (d2 - d6), weight);
        const double va = d3 * d6 - d5 * d4;
        if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
            return keep2(s, j, k, (d4 - d3) / ((d4 - d3) + (d5 - d6)), weight);
        const double denom = 1.0 / (va + vb + vc);
        s.keep(i, j, k);
        weight[1] = vb * denom, weight[2] = vc * denom, weight[0] = 1.0 - weight[1] - weight[2];
    }

    static void keep1(Simplex& s, int i, std::array<double, 4>& weight) {
        s.keep(i);
        weight[0] = 1.0;
    }
    static void keep2(Simplex& s, int i, int j, double t, std::array<double, 4>& weight) {
        s.keep(i, j);
        weight[0] = 1.0 - t, weight[1] = t;
    }

    // Each face whose plane has the origin on the other side from the fourth vertex is a candidate
    // (a flat tetrahedron makes every face one); the nearest candidate's point wins.
    static bool tetrahedron(Simplex& s, std::array<double, 4>& weight) {
        static constexpr int kFaces[4][4] = {{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}, {1, 3, 2, 0}};
        const Simplex whole = s;
        double best = std::numeric_limits<double>::infinity();
        bool outside_any = false;
        for (const auto& f : kFaces) {
            const V& a = whole.p[static_cast<std::size_t>(f[0])];
            const V n = (whole.p[static_cast<std::size_t>(f[1])] - a).cross(whole.p[static_cast<std::size_t>(f[2])] - a);
            const double origin_side = -a.dot(n);
            const double other_side = (whole.p[static_cast<std::size_t>(f[3])] - a).dot(n);
            if (origin_side * other_side > 0.0) continue;  // the origin is on the tetrahedron's side
            outside_any = true;
            Simplex candidate = whole;
            std::array<double, 4> w{};
            triangle(candidate, f[0], f[1], f[2], w);
            V point = V::Zero();
            for (int m = 0; m < candidate.n; ++m) point += w[static_cast<std::size_t>(m)] * candidate.p[static_cast<std::size_t>(m)];
            if (point.squaredNorm() < best) {
                best = point.squaredNorm();
                s = candidate;
                weight = w;
            }
        }
        return outside_any;
    }
};

// The GJK tetrahedron (or blown-up segment) around the origin, ready for EPA; false when A and B
// are apart or only touch.
bool enclosing_simplex(const MinkowskiDifference& support_ab, Simplex& s, const GjkEpaOptions& options) {
    const GjkResult gjk = run_gjk(support_ab, s, options);
    if (gjk == GjkResult::Apart) return false;
    return gjk != GjkResult::OnSegment || blow_up_segment(support_ab, s);
}

}  // namespace

bool gjk_intersect(const ConvexShape& a, const ConvexShape& b, double margin, const GjkEpaOptions& options) {
    const MinkowskiDifference support_ab{a, b, 0.5 * margin};
    Simplex s;
    return run_gjk(support_ab, s, options) != GjkResult::Apart;
}

double gjk_epa_depth(const ConvexShape& a, const ConvexShape& b, double margin, const GjkEpaOptions& options) {
    const MinkowskiDifference support_ab{a, b, 0.5 * margin};
    Simplex s;
    if (!enclosing_simplex(support_ab, s, options)) return 0.0;
    return run_epa(support_ab, s, options, nullptr);
}

bool gjk_closest_points(const ConvexShape& a, const ConvexShape& b, ClosestPoints& out, const GjkEpaOptions& options,
                        const Eigen::Vector3d* direction) {
    // GJK as a distance algorithm (Gilbert, Johnson, Keerthi 1988; the stopping rule of van den
    // Bergen, J. Graphics Tools 4(2), 1999): v is the point of the current simplex nearest the
    // origin, w the support point of A - B against v; |v| - v.w / |v| bounds how far |v| is above
    // the distance, and the loop stops when that is below the tolerance.
    const MinkowskiDifference support_ab{a, b, 0.0};
    Simplex s;
    std::array<double, 4> weight{1.0, 0.0, 0.0, 0.0};
    ClosestOnSimplex closest;
    // v only sets the first search direction (-v); the simplex starts from that support point.
    V v = direction != nullptr && direction->squaredNorm() > 0.0 ? V(-*direction) : V(a.p - b.p);
    if (v.squaredNorm() < 1e-24) return false;
    s.n = 0;
    for (int it = 0; it < options.max_distance_iterations; ++it) {
        const Vertex w = support_ab(-v);
        const double vv = v.squaredNorm();
        if (s.n > 0 && vv - v.dot(w.w) <= options.distance_tolerance * std::sqrt(vv)) break;
        bool repeated = false;
        for (int k = 0; k < s.n; ++k) repeated = repeated || (s.p[static_cast<std::size_t>(k)] - w.w).squaredNorm() < 1e-28;
        if (repeated) break;
        Simplex next = s;
        next.push_front(w);
        std::array<double, 4> next_weight{};
        if (!closest(next, next_weight)) return false;  // the origin is inside: they overlap
        V next_v = V::Zero();
        for (int k = 0; k < next.n; ++k) next_v += next_weight[static_cast<std::size_t>(k)] * next.p[static_cast<std::size_t>(k)];
        if (next_v.squaredNorm() < 1e-24) return false;  // touching or overlapping
        if (s.n > 0 && next_v.squaredNorm() >= vv) break;  // no progress: rounding, v is the answer
        s = next, weight = next_weight, v = next_v;
    }
    out.distance = v.norm();
    out.point_a = V::Zero();
    for (int k = 0; k < s.n; ++k) out.point_a += weight[static_cast<std::size_t>(k)] * s.from[static_cast<std::size_t>(k)].a;
    out.point_b = out.point_a - v;
    return true;
}

bool gjk_epa_penetration(const ConvexShape& a, const ConvexShape& b, PenetrationWitness& out,
                         const GjkEpaOptions& options) {
    const MinkowskiDifference support_ab{a, b, 0.0};
    Simplex s;
    if (!enclosing_simplex(support_ab, s, options)) return false;
    return run_epa(support_ab, s, options, &out) > 0.0;
}

}  // namespace mimic::collision
