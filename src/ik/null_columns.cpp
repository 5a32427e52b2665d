// null_columns_of_zq (small_dense.hpp): the free basis after a level, (Z Q)[:, k:], row by row.
//
// Z Q = Z - ((Z Y) T) Y^T (compact WY, Schreiber & Van Loan 1989) acts on each row of Z alone:
// z_i <- z_i - ((z_i Y) T) Y^T. So a block of B rows is finished in one pass with its k partial
// products held in registers: Z's block is read twice and written once. Column operations
// (w_j += y_cj z_c over whole columns) instead stream every column of Z through memory once per
// reflector, and at these sizes (n = 36, r <= 24, k <= 6 on the thesis stack) the loads and
// stores, not the multiplications, set the cost: that form measured 35 % of the solve in perf.
// Fixed k and B (template) let the compiler keep the accumulators in registers; larger k (the
// 12-row wrists and the posture of the retarget pipeline) take the column form.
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

// Rows [i0, i0 + 2V) of z: w = z Y (1 x K per row), wt = w T, then z[:, c] -= wt Y[c, :]^T for
// c >= K. Y holds explicit zeros above its unit diagonal (form_wy), so the products run over
// every column without a triangular test.
template <int K, int V>
void null_columns_rows(const Pair* yd, const Eigen::Ref<const Eigen::MatrixXd>& t, Index rows,
                       Eigen::Ref<Eigen::MatrixXd> z, Index i0) {
    Pair w[K][V];
    for (int j = 0; j < K; ++j)
        for (int v = 0; v < V; ++v) w[j][v] = Pair{0.0, 0.0};
    for (Index c = 0; c < rows; ++c) {
        const double* zc = &z.coeffRef(i0, c);
        Pair zv[V];
        for (int v = 0; v < V; ++v) zv[v] = load_pair(zc + 2 * v);
        for (int j = 0; j < K; ++j)
            for (int v = 0; v < V; ++v) w[j][v] += yd[c * K + j] * zv[v];
    }
    Pair wt[K][V];  // w T, T upper triangular
    for (int j = 0; j < K; ++j)
        for (int v = 0; v < V; ++v) {
            Pair s = {0.0, 0.0};
            for (int i = 0; i <= j; ++i) s += w[i][v] * broadcast(t(i, j));
            wt[j][v] = s;
        }
    for (Index c = K; c < rows; ++c) {
        double* zc = &z.coeffRef(i0, c);
        Pair zv[V];
        for (int v = 0; v < V; ++v) zv[v] = load_pair(zc + 2 * v);
        for (int j = 0; j < K; ++j)
            for (int v = 0; v < V; ++v) zv[v] -= yd[c * K + j] * wt[j][v];
        for (int v = 0; v < V; ++v) store_pair(zc + 2 * v, zv[v]);
    }
}

// One row (the last of an odd n): the same products on scalars.
template <int K>
void null_columns_row(const Eigen::Ref<const Eigen::MatrixXd>& y, const Eigen::Ref<const Eigen::MatrixXd>& t,
                      Index rows, Eigen::Ref<Eigen::MatrixXd> z, Index i) {
    double w[K] = {};
    for (Index c = 0; c < rows; ++c)
        for (int j = 0; j < K; ++j) w[j] += y(c, j) * z(i, c);
    double wt[K];
    for (int j = 0; j < K; ++j) {
        double s = 0.0;
        for (int a = 0; a <= j; ++a) s += w[a] * t(a, j);
        wt[j] = s;
    }
    for (Index c = K; c < rows; ++c) {
        double s = z(i, c);
        for (int j = 0; j < K; ++j) s -= y(c, j) * wt[j];
        z(i, c) = s;
    }
}

// Blocks of 4 rows (2 rows when 2 x K accumulator pairs would not fit the 16 SSE registers),
// then the remaining rows.
// Y's entries are broadcast into pairs once (row-major, yd[c K + j] = (y_cj, y_cj)), not once per
// block of rows. Returns false beyond kMaxBasis columns (the caller takes the column form).
constexpr Index kMaxBasis = 64;

template <int K>
bool null_columns_fixed(const Eigen::Ref<const Eigen::MatrixXd>& y, const Eigen::Ref<const Eigen::MatrixXd>& t,
                        Index rows, Eigen::Ref<Eigen::MatrixXd> z) {
    if (rows > kMaxBasis) return false;
    Pair yd[kMaxBasis * K];
    for (Index c = 0; c < rows; ++c)
        for (int j = 0; j < K; ++j) yd[c * K + j] = broadcast(y(c, j));
    constexpr int V = K <= 6 ? 2 : 1;
    const Index n = z.rows();
    Index i = 0;
    for (; i + 2 * V <= n; i += 2 * V) null_columns_rows<K, V>(yd, t, rows, z, i);
    for (; i + 2 <= n; i += 2) null_columns_rows<K, 1>(yd, t, rows, z, i);
    for (; i < n; ++i) null_columns_row<K>(y, t, rows, z, i);
    return true;
}

// The column form for any k: w = z Y, wt = w T, z[:, k:] -= wt Y[k:, :]^T, skipping zeros of Y.
void null_columns_any(const Eigen::Ref<const Eigen::MatrixXd>& y, const Eigen::Ref<const Eigen::MatrixXd>& t,
                      Index k, Index rows, Eigen::Ref<Eigen::MatrixXd> z, Eigen::Ref<Eigen::MatrixXd> w,
                      Eigen::Ref<Eigen::MatrixXd> wt) {
    const Index n = z.rows();
    for (Index j = 0; j < k; ++j) {
        auto wj = w.col(j).head(n);
        wj = z.col(j);
        for (Index c = j + 1; c < rows; ++c)
            if (y(c, j) != 0.0) wj += y(c, j) * z.col(c);
    }
    for (Index j = k - 1; j >= 0; --j) {  // wt = w t, t upper triangular
        auto col = wt.col(j).head(n);
        col = t(j, j) * w.col(j).head(n);
        for (Index i = 0; i < j; ++i)
            if (t(i, j) != 0.0) col += t(i, j) * w.col(i).head(n);
    }
    for (Index c = k; c < rows; ++c) {
        auto zc = z.col(c);
        for (Index j = 0; j < k; ++j)
            if (y(c, j) != 0.0) zc -= y(c, j) * wt.col(j).head(n);
    }
}

}  // namespace

void null_columns_of_zq(const Eigen::Ref<const Eigen::MatrixXd>& qr,
                        const Eigen::Ref<const Eigen::VectorXd>& tau, int k, Eigen::Ref<Eigen::MatrixXd> z,
                        Eigen::Ref<Eigen::MatrixXd> y, Eigen::Ref<Eigen::MatrixXd> t,
                        Eigen::Ref<Eigen::MatrixXd> w, Eigen::Ref<Eigen::MatrixXd> wt) {
    const Index rows = qr.rows();
    form_wy(qr, tau, k, y, t);
    bool done = false;
    switch (k) {
        case 1: done = null_columns_fixed<1>(y, t, rows, z); break;
        case 2: done = null_columns_fixed<2>(y, t, rows, z); break;
        case 3: done = null_columns_fixed<3>(y, t, rows, z); break;
        case 4: done = null_columns_fixed<4>(y, t, rows, z); break;
        case 5: done = null_columns_fixed<5>(y, t, rows, z); break;
        case 6: done = null_columns_fixed<6>(y, t, rows, z); break;
        case 7: done = null_columns_fixed<7>(y, t, rows, z); break;
        case 8: done = null_columns_fixed<8>(y, t, rows, z); break;
        default: break;
    }
    if (!done) null_columns_any(y, t, k, rows, z, w, wt);
}

}  // namespace mimic::ik
