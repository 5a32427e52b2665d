// projected_jacobian_t (small_dense.hpp): A^T = (W^1/2 J Z)^T over the variables a level moves.
//
// A(c, b) = sqrt(w_c) sum_a J(c, v_a) Z(v_a, b), v the moved variables (a wrist: 14 of 36). J's
// moved columns are gathered once, transposed and padded to an even row count, so that rows
// (c, c + 1) of J are one SIMD pair; each column b of Z is then read once per pair of columns b
// with every row's partial sum in registers. The dot-product form it replaces (one reduction per
// entry of A, 144 of them for a wrist on HRP-2) measured 16 % of the solve in perf once the WY
// update was blocked. The sum runs in the order of v and then the weight multiplies it, so the
// result differs from the dot-product form by the rounding of the additions only.
#include <Eigen/Core>

#include "src/ik/simd_pair.hpp"
#include "src/ik/small_dense.hpp"

namespace mimic::ik {

namespace {

using Eigen::Index;
using simd::broadcast;
using simd::load_pair;
using simd::Pair;

// Columns [b0, b0 + NB) of Z against P pairs of J's rows; jt: 2P x s, column a = J's rows at v_a.
template <int P, int NB>
void projected_columns(const double* jt, const int* moved, Index s, const Eigen::Ref<const Eigen::MatrixXd>& z,
                       Index b0, Index m, const Eigen::Ref<const Eigen::VectorXd>& sqrtw,
                       Eigen::Ref<Eigen::MatrixXd> at) {
    Pair acc[NB][P];
    for (int b = 0; b < NB; ++b)
        for (int p = 0; p < P; ++p) acc[b][p] = Pair{0.0, 0.0};
    const double* zcol[NB];
    for (int b = 0; b < NB; ++b) zcol[b] = &z.coeffRef(0, b0 + b);
    for (Index a = 0; a < s; ++a) {
        const int va = moved[a];
        Pair zb[NB];
        for (int b = 0; b < NB; ++b) zb[b] = broadcast(zcol[b][va]);
        const double* ja = jt + a * 2 * P;
        for (int p = 0; p < P; ++p) {
            const Pair j2 = load_pair(ja + 2 * p);
            for (int b = 0; b < NB; ++b) acc[b][p] += zb[b] * j2;
        }
    }
    for (int b = 0; b < NB; ++b)
        for (Index c = 0; c < m; ++c) at(b0 + b, c) = acc[b][c / 2][c % 2] * sqrtw[c];
}

template <int P>
void projected_all(const double* jt, const int* moved, Index s, const Eigen::Ref<const Eigen::MatrixXd>& z,
                   Index m, const Eigen::Ref<const Eigen::VectorXd>& sqrtw, Eigen::Ref<Eigen::MatrixXd> at) {
    const Index r = z.cols();
    Index b = 0;
    for (; b + 2 <= r; b += 2) projected_columns<P, 2>(jt, moved, s, z, b, m, sqrtw, at);
    for (; b < r; ++b) projected_columns<P, 1>(jt, moved, s, z, b, m, sqrtw, at);
}

}  // namespace

bool projected_jacobian_t(const Eigen::Ref<const Eigen::MatrixXd>& jac, const int* moved, int s,
                          const Eigen::Ref<const Eigen::MatrixXd>& z, const Eigen::Ref<const Eigen::VectorXd>& sqrtw,
                          Eigen::Ref<Eigen::MatrixXd> at, Eigen::Ref<Eigen::VectorXd> scratch) {
    const Index m = jac.rows();
    const int pairs = static_cast<int>((m + 1) / 2);
    if (pairs > 6 || scratch.size() < 2 * pairs * s) return false;
    double* jt = scratch.data();
    for (Index a = 0; a < s; ++a) {
        double* col = jt + a * 2 * pairs;
        for (Index c = 0; c < m; ++c) col[c] = jac(c, moved[a]);
        if (m % 2 == 1) col[m] = 0.0;
    }
    switch (pairs) {
        case 1: projected_all<1>(jt, moved, s, z, m, sqrtw, at); break;
        case 2: projected_all<2>(jt, moved, s, z, m, sqrtw, at); break;
        case 3: projected_all<3>(jt, moved, s, z, m, sqrtw, at); break;
        case 4: projected_all<4>(jt, moved, s, z, m, sqrtw, at); break;
        case 5: projected_all<5>(jt, moved, s, z, m, sqrtw, at); break;
        default: projected_all<6>(jt, moved, s, z, m, sqrtw, at); break;
    }
    return true;
}

}  // namespace mimic::ik
