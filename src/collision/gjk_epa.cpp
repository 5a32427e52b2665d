#include "src/collision/gjk_epa.hpp"

#include <array>
#include <limits>

namespace mimic::collision {
namespace {

using V = Eigen::Vector3d;

bool same_direction(const V& a, const V& b) { return a.dot(b) > 0.0; }

// A - B grown by margin: support_{A-B}(d) = support_A(d) - support_B(-d).
struct MinkowskiDifference {
    const ConvexShape& a;
    const ConvexShape& b;
    double half_margin;
    V operator()(const V& d) const { return support(a, d, half_margin) - support(b, -d, half_margin); }
};

// GJK simplex, newest point first.
struct Simplex {
    std::array<V, 4> p;
    int n = 0;
    void push_front(const V& v) {
        for (int k = n; k > 0; --k) p[static_cast<std::size_t>(k)] = p[static_cast<std::size_t>(k - 1)];
        p[0] = v;
        n = n < 4 ? n + 1 : 4;
    }
    void set(const V& a) { p[0] = a; n = 1; }
    void set(const V& a, const V& b) { p[0] = a; p[1] = b; n = 2; }
    void set(const V& a, const V& b, const V& c) { p[0] = a; p[1] = b; p[2] = c; n = 3; }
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
        s.set(a);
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
            s.set(a, c);
            return line(s, d);
        }
        s.set(a, b);
        return line(s, d);
    }
    if (same_direction(ab.cross(abc), ao)) {
        s.set(a, b);
        return line(s, d);
    }
    if (same_direction(abc, ao)) {
        d = abc;
    } else {
        s.set(a, c, b);
        d = -abc;
    }
    return Step::Continue;
}

Step tetrahedron(Simplex& s, V& d) {
    const V a = s.p[0], b = s.p[1], c = s.p[2], e = s.p[3];
    const V ab = b - a, ac = c - a, ae = e - a, ao = -a;
    if (same_direction(ab.cross(ac), ao)) {
        s.set(a, b, c);
        return triangle(s, d);
    }
    if (same_direction(ac.cross(ae), ao)) {
        s.set(a, c, e);
        return triangle(s, d);
    }
    if (same_direction(ae.cross(ab), ao)) {
        s.set(a, e, b);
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
    s.set(support_ab(d));
    d = -s.p[0];
    if (d.squaredNorm() < 1e-24) return GjkResult::Apart;  // a support point at the origin: touching
    for (int it = 0; it < options.max_gjk_iterations; ++it) {
        const V w = support_ab(d);
        // w . d <= 0: the plane through the origin normal to d separates (or they only touch).
        if (w.dot(d) <= 1e-12 * d.norm()) return GjkResult::Apart;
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
        const double angle = step * (3.14159265358979323846 / 3.0);
        const V dir = std::cos(angle) * e1 + std::sin(angle) * e2;
        const V c = support_ab(dir);
        const V n = ab.cross(c - a);
        if (n.squaredNorm() < 1e-18 * len2) continue;
        const V up = support_ab(n), down = support_ab(-n);
        const double du = std::abs(n.normalized().dot(up - a)), dd = std::abs(n.normalized().dot(down - a));
        if (std::max(du, dd) < 1e-9) return false;
        s.p[0] = a;
        s.p[1] = b;
        s.p[2] = c;
        s.p[3] = du >= dd ? up : down;
        s.n = 4;
        return true;
    }
    return false;
}

struct Face {
    int a, b, c;
    V n;       // unit outward normal
    double d;  // distance of the face plane from the origin
};

// EPA on a tetrahedron of A - B that contains the origin (possibly on its boundary).
double run_epa(const MinkowskiDifference& support_ab, const Simplex& s, const GjkEpaOptions& options) {
    constexpr int kMaxVertices = 128;
    constexpr int kMaxFaces = 256;
    std::array<V, kMaxVertices> vertex;
    std::array<Face, kMaxFaces> face;
    std::array<std::array<int, 2>, 3 * kMaxFaces> edge;
    int nv = 4, nf = 0;
    for (int k = 0; k < 4; ++k) vertex[static_cast<std::size_t>(k)] = s.p[static_cast<std::size_t>(k)];
    const V inside = 0.25 * (vertex[0] + vertex[1] + vertex[2] + vertex[3]);
    const auto make_face = [&](int a, int b, int c, bool orient) -> bool {
        const V& va = vertex[static_cast<std::size_t>(a)];
        V n = (vertex[static_cast<std::size_t>(b)] - va).cross(vertex[static_cast<std::size_t>(c)] - va);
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

    double best = 0.0;
    for (int it = 0; it < options.max_epa_iterations; ++it) {
        int closest = 0;
        for (int f = 1; f < nf; ++f)
            if (face[static_cast<std::size_t>(f)].d < face[static_cast<std::size_t>(closest)].d) closest = f;
        const Face nearest = face[static_cast<std::size_t>(closest)];
        best = nearest.d;
        const V w = support_ab(nearest.n);
        if (w.dot(nearest.n) - nearest.d < options.tolerance || nv >= kMaxVertices) return best;
        const int iw = nv;
        vertex[static_cast<std::size_t>(nv++)] = w;
        // Remove every face w sees; the edges they do not share form the horizon.
        int ne = 0;
        int kept = 0;
        for (int f = 0; f < nf; ++f) {
            const Face& fc = face[static_cast<std::size_t>(f)];
            if (fc.n.dot(w - vertex[static_cast<std::size_t>(fc.a)]) > 0.0) {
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
        if (nf == 0) return best;
    }
    return best;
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
    const GjkResult gjk = run_gjk(support_ab, s, options);
    if (gjk == GjkResult::Apart) return 0.0;
    if (gjk == GjkResult::OnSegment && !blow_up_segment(support_ab, s)) return 0.0;
    return run_epa(support_ab, s, options);
}

}  // namespace mimic::collision
