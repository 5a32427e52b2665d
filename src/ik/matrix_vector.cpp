// matrix_vector (small_dense.hpp): y = A x for the solver's small column-major blocks.
//
// Every level computes J x (m x n) and its step Z y (n x r), and the solve ends with J x for
// each level: 24 products of 2 to 36 rows per solve on the thesis stack. Eigen's general
// matrix-vector kernel sets up blocking for each call, which at these sizes cost more than the
// arithmetic (9 % of the solve in perf). Here: 8, 4 or 2 rows at a time in SIMD
// pairs, then a last odd row.
#include <Eigen/Core>

#include "src/ik/simd_pair.hpp"
#include "src/ik/small_dense.hpp"

namespace mimic::ik {

namespace {

using Eigen::Index;
using simd::broadcast;
using simd::load_pair;
using simd::Pair;
using simd::store_pair;

// Rows [0, 2V) of a x. With few rows the sum over the columns is one chain of dependent
// additions (latency-bound: J x for a 2-row level is 36 additions in a row), so U = 4 / V partial
// sums over interleaved columns run side by side.
template <int V>
void rows_times(const double* a, Index lda, Index cols, const double* x, double* y) {
    constexpr int U = V >= 4 ? 1 : 4 / V;
    Pair acc[U][V];
    for (int u = 0; u < U; ++u)
        for (int v = 0; v < V; ++v) acc[u][v] = Pair{0.0, 0.0};
    Index c = 0;
    for (; c + U <= cols; c += U)
        for (int u = 0; u < U; ++u) {
            const Pair xc = broadcast(x[c + u]);
            const double* col = a + (c + u) * lda;
            for (int v = 0; v < V; ++v) acc[u][v] += load_pair(col + 2 * v) * xc;
        }
    for (; c < cols; ++c) {
        const Pair xc = broadcast(x[c]);
        const double* col = a + c * lda;
        for (int v = 0; v < V; ++v) acc[0][v] += load_pair(col + 2 * v) * xc;
    }
    for (int u = 1; u < U; ++u)
        for (int v = 0; v < V; ++v) acc[0][v] += acc[u][v];
    for (int v = 0; v < V; ++v) store_pair(y + 2 * v, acc[0][v]);
}

}  // namespace

void matrix_vector(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::VectorXd>& x,
                   Eigen::Ref<Eigen::VectorXd> y) {
    const Index rows = a.rows();
    const Index cols = a.cols();
    const Index lda = a.outerStride();
    const double* pa = a.data();
    const double* px = x.data();
    double* py = y.data();
    Index i = 0;
    for (; i + 8 <= rows; i += 8) rows_times<4>(pa + i, lda, cols, px, py + i);
    if (i + 4 <= rows) rows_times<2>(pa + i, lda, cols, px, py + i), i += 4;
    if (i + 2 <= rows) rows_times<1>(pa + i, lda, cols, px, py + i), i += 2;
    if (i < rows) {
        double s[4] = {};
        Index c = 0;
        for (; c + 4 <= cols; c += 4)
            for (int u = 0; u < 4; ++u) s[u] += pa[i + (c + u) * lda] * px[c + u];
        for (; c < cols; ++c) s[0] += pa[i + c * lda] * px[c];
        py[i] = (s[0] + s[1]) + (s[2] + s[3]);
    }
}

}  // namespace mimic::ik
