#include "src/ik/small_dense.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "src/ik/simd_pair.hpp"

namespace mimic::ik {

double make_householder(Eigen::Ref<Eigen::VectorXd> x) {
    const Eigen::Index n = x.size();
    if (n == 0) return 0.0;
    const double alpha = x[0];
    const double tail = x.tail(n - 1).squaredNorm();
    if (tail == 0.0) return 0.0;  // already a multiple of e_0: H = I
    const double mu = std::sqrt(alpha * alpha + tail);
    // beta takes the sign opposite to alpha so alpha - beta does not cancel (dlarfg).
    const double beta = alpha <= 0.0 ? mu : -mu;
    x.tail(n - 1) *= 1.0 / (alpha - beta);  // one division, not n - 1
    x[0] = beta;
    return (beta - alpha) / beta;
}

using simd::axpy_raw;
using simd::dot_raw;

void householder_qr(Eigen::Ref<Eigen::MatrixXd> a, Eigen::Ref<Eigen::VectorXd> tau) {
    const Eigen::Index rows = a.rows();
    const Eigen::Index cols = a.cols();
    const Eigen::Index k = std::min(rows, cols);
    const Eigen::Index lda = a.outerStride();
    for (Eigen::Index j = 0; j < k; ++j) {
        const Eigen::Index len = rows - j;
        double* x = a.data() + j * lda + j;  // column j from the diagonal down
        // The reflector (make_householder on raw storage): x <- [beta; essential], tau.
        const double alpha = x[0];
        const double tail = dot_raw(x + 1, x + 1, len - 1);
        if (tail == 0.0) {
            tau[j] = 0.0;
            continue;
        }
        const double mu = std::sqrt(alpha * alpha + tail);
        const double beta = alpha <= 0.0 ? mu : -mu;
        const double scale = 1.0 / (alpha - beta);
        for (Eigen::Index i = 1; i < len; ++i) x[i] *= scale;
        x[0] = beta;
        const double t = (beta - alpha) / beta;
        tau[j] = t;
        const double* ess = x + 1;
        for (Eigen::Index c = j + 1; c < cols; ++c) {
            double* y = a.data() + c * lda + j;
            const double w = t * (y[0] + dot_raw(ess, y + 1, len - 1));
            y[0] -= w;
            axpy_raw(w, ess, y + 1, len - 1);
        }
    }
}

namespace {

// y <- H_j y, H_j = I - tau_j v_j v_j^T with v_j = (1, the essential part below the diagonal of
// column j of qr): one Householder reflector of the compact QR.
void apply_reflector(const Eigen::Ref<const Eigen::MatrixXd>& qr, double tau, Eigen::Index j,
                     Eigen::Ref<Eigen::VectorXd> y) {
    if (tau == 0.0) return;
    const Eigen::Index len = qr.rows() - j;
    const double* ess = qr.data() + j * qr.outerStride() + j + 1;
    double* s = y.data() + j;
    const double w = tau * (s[0] + dot_raw(ess, s + 1, len - 1));
    s[0] -= w;
    axpy_raw(w, ess, s + 1, len - 1);
}

}  // namespace

void apply_q(const Eigen::Ref<const Eigen::MatrixXd>& qr, const Eigen::Ref<const Eigen::VectorXd>& tau,
             int k, Eigen::Ref<Eigen::VectorXd> y) {
    for (Eigen::Index j = k - 1; j >= 0; --j) apply_reflector(qr, tau[j], j, y);  // Q y = H_0 (H_1 (... H_{k-1} y))
}

void apply_qt(const Eigen::Ref<const Eigen::MatrixXd>& qr, const Eigen::Ref<const Eigen::VectorXd>& tau,
              int k, Eigen::Ref<Eigen::VectorXd> y) {
    for (Eigen::Index j = 0; j < k; ++j) apply_reflector(qr, tau[j], j, y);  // Q^T y = H_{k-1} (... (H_0 y))
}

void apply_householder_right(Eigen::Ref<Eigen::MatrixXd> z, int first,
                             const Eigen::Ref<const Eigen::VectorXd>& essential, double tau,
                             Eigen::Ref<Eigen::VectorXd> work) {
    if (tau == 0.0) return;
    const Eigen::Index len = essential.size() + 1;
    auto block = z.middleCols(first, len);
    // w = z v (v = [1; essential]), then z <- z - tau w v^T.
    work.noalias() = block.rightCols(len - 1) * essential;
    work += block.col(0);
    work *= tau;
    block.col(0) -= work;
    block.rightCols(len - 1).noalias() -= work * essential.transpose();
}

void form_wy(const Eigen::Ref<const Eigen::MatrixXd>& qr, const Eigen::Ref<const Eigen::VectorXd>& tau, int k,
             Eigen::Ref<Eigen::MatrixXd> y, Eigen::Ref<Eigen::MatrixXd> t) {
    const Eigen::Index rows = qr.rows();
    // Y: unit lower trapezoidal, the reflectors' vectors.
    for (Eigen::Index j = 0; j < k; ++j) {
        y.col(j).head(j).setZero();
        y(j, j) = 1.0;
        y.col(j).tail(rows - j - 1) = qr.col(j).tail(rows - j - 1);
    }
    // T upper triangular with H_0 ... H_{k-1} = I - Y T Y^T: column j is
    // T(0:j, j) = -tau_j T(0:j, 0:j) Y(:, 0:j)^T y_j, T(j, j) = tau_j (dlarft, forward columnwise).
    t.setZero();
    for (Eigen::Index j = 0; j < k; ++j) {
        t(j, j) = tau[j];
        if (j == 0 || tau[j] == 0.0) continue;
        auto col = t.col(j).head(j);
        const double* yj = y.data() + j * y.outerStride() + j;
        for (Eigen::Index i = 0; i < j; ++i)
            col[i] = -tau[j] * dot_raw(y.data() + i * y.outerStride() + j, yj, rows - j);
        for (Eigen::Index i = 0; i < j; ++i) {  // col <- T(0:j, 0:j) col, upper triangular, top down
            double s = 0.0;
            for (Eigen::Index c = i; c < j; ++c) s += t(i, c) * col[c];
            col[i] = s;
        }
    }
}

bool all_finite(const Eigen::Ref<const Eigen::MatrixXd>& a) {
    double acc = 0.0;
    for (Eigen::Index c = 0; c < a.cols(); ++c) acc += (a.col(c).array() * 0.0).sum();
    return acc == 0.0;
}

int jacobi_svd(Eigen::Ref<Eigen::MatrixXd> b, Eigen::Ref<Eigen::MatrixXd> v, Eigen::Ref<Eigen::VectorXd> norms) {
    const Eigen::Index cols = b.cols();
    v.setIdentity();
    // Columns count as orthogonal when |b_p . b_q| <= tol ||b_p|| ||b_q||, tol of the order of
    // the rounding of a dot product of this length (Demmel & Veselic 1992, §4).
    const double tol = static_cast<double>(b.rows()) * std::numeric_limits<double>::epsilon();
    // A column below rounding of the largest one is a zero singular value already: rotating it
    // against the others only churns rounding noise (and, once its squared norm underflows, never
    // passes the test below: 60 sweeps of denormal arithmetic on every rank-deficient level).
    double largest = 0.0;
    for (Eigen::Index c = 0; c < cols; ++c) largest = std::max(largest, b.col(c).squaredNorm());
    const double negligible = largest * tol * tol;
    constexpr int kMaxSweeps = 60;  // quadratic convergence: 5 to 10 sweeps in practice
    // Squared column norms, kept up to date through each rotation instead of recomputed for every
    // pair: with the rotation below, ||b_p'||^2 = alpha - t gamma and ||b_q'||^2 = beta + t gamma
    // (Rutishauser's update; de Rijk 1989), which leaves one dot product per pair instead of
    // three. They are recomputed at the start of every sweep so rounding cannot accumulate.
    auto norm2 = norms.head(cols);
    int sweep = 0;
    for (; sweep < kMaxSweeps; ++sweep) {
        bool rotated = false;
        for (Eigen::Index c = 0; c < cols; ++c) norm2[c] = b.col(c).squaredNorm();
        for (Eigen::Index p = 0; p + 1 < cols; ++p) {
            for (Eigen::Index q = p + 1; q < cols; ++q) {
                const double alpha = norm2[p];
                const double beta = norm2[q];
                if (alpha <= negligible || beta <= negligible) continue;
                const double gamma = b.col(p).dot(b.col(q));
                if (gamma == 0.0 || std::abs(gamma) <= tol * std::sqrt(alpha) * std::sqrt(beta)) continue;
                // Rotation that zeroes the (p, q) entry of the 2x2 Gram matrix (Rutishauser).
                const double zeta = (beta - alpha) / (2.0 * gamma);
                const double t = (zeta >= 0.0 ? 1.0 : -1.0) / (std::abs(zeta) + std::sqrt(1.0 + zeta * zeta));
                const double c = 1.0 / std::sqrt(1.0 + t * t);
                const double s = c * t;
                for (Eigen::Index i = 0; i < b.rows(); ++i) {
                    const double bp = b(i, p);
                    const double bq = b(i, q);
                    b(i, p) = c * bp - s * bq;
                    b(i, q) = s * bp + c * bq;
                }
                for (Eigen::Index i = 0; i < cols; ++i) {
                    const double vp = v(i, p);
                    const double vq = v(i, q);
                    v(i, p) = c * vp - s * vq;
                    v(i, q) = s * vp + c * vq;
                }
                norm2[p] = std::max(alpha - t * gamma, 0.0);
                norm2[q] = beta + t * gamma;
                rotated = true;
            }
        }
        if (!rotated) break;
    }
    return sweep;
}

bool singular_values_exceed(const Eigen::Ref<const Eigen::MatrixXd>& r, double eps,
                            Eigen::Ref<Eigen::MatrixXd> g) {
    const Eigen::Index m = r.rows();
    const Eigen::Index ldr = r.outerStride();
    const Eigen::Index ldg = g.outerStride();
    const double* pr = r.data();
    double* pg = g.data();
    // g = r r^T - eps^2 I (lower triangle), r upper triangular: g_ab = sum_{c >= max(a,b)} r_ac r_bc.
    // Raw column-major indexing: k <= 12 here, where Eigen's Ref indexing is most of the cost.
    for (Eigen::Index a = 0; a < m; ++a)
        for (Eigen::Index b = 0; b <= a; ++b) {
            double s = 0.0;
            for (Eigen::Index c = a; c < m; ++c) s += pr[a + c * ldr] * pr[b + c * ldr];
            pg[a + b * ldg] = s - (a == b ? eps * eps : 0.0);
        }
    // In-place Cholesky (lower): positive pivots <=> r r^T - eps^2 I positive definite.
    for (Eigen::Index j = 0; j < m; ++j) {
        double d = pg[j + j * ldg];
        for (Eigen::Index c = 0; c < j; ++c) d -= pg[j + c * ldg] * pg[j + c * ldg];
        if (!(d > 0.0)) return false;
        d = std::sqrt(d);
        pg[j + j * ldg] = d;
        for (Eigen::Index i = j + 1; i < m; ++i) {
            double s = pg[i + j * ldg];
            for (Eigen::Index c = 0; c < j; ++c) s -= pg[i + c * ldg] * pg[j + c * ldg];
            pg[i + j * ldg] = s / d;
        }
    }
    return true;
}

}  // namespace mimic::ik
