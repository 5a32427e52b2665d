#include "src/ik/prioritized_solver.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "src/ik/simd_pair.hpp"
#include "src/ik/small_dense.hpp"

namespace mimic::ik {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Without damping (lambda_max = 0), singular values below this fraction of the largest count as
// zero: the plain pseudo-inverse's rank decision.
constexpr double kRankTolerance = 1e-12;
}  // namespace

PrioritizedSolver::PrioritizedSolver(int n_variables, int max_rows, int max_levels,
                                     SolverSettings settings)
    : settings_(settings), n_(n_variables), max_rows_(max_rows), max_levels_(max_levels) {
    if (n_variables < 0 || max_rows < 0 || max_levels < 0)
        throw std::invalid_argument("PrioritizedSolver: negative size");
    if (!(settings.epsilon > 0.0) || !(settings.lambda_max >= 0.0) ||
        !std::isfinite(settings.epsilon) || !std::isfinite(settings.lambda_max))
        throw std::invalid_argument("PrioritizedSolver: need epsilon > 0 and lambda_max >= 0");
    const int kmax = std::min(n_, max_rows_);
    z_.setZero(n_, n_);
    fixed_.assign(static_cast<std::size_t>(n_), 0);
    x_.setZero(n_);
    d_.setZero(n_);
    trial_.setZero(n_);
    work_.setZero(n_);
    coords_.setZero(n_);
    at_.setZero(n_, max_rows_);
    tau_.setZero(kmax);
    e_.setZero(max_rows_);
    sqrtw_.setZero(max_rows_);
    b_.setZero(max_rows_, kmax);
    tau2_.setZero(kmax);
    qe_.setZero(max_rows_);
    svd_.setZero(kmax, kmax);
    v_.setZero(kmax, kmax);
    g_.setZero(kmax, kmax);
    keep_.setZero(kmax);
    kept_.setZero(n_, kmax);
    wy_y_.setZero(n_, kmax);
    wy_t_.setZero(kmax, kmax);
    wy_w_.setZero(n_, kmax);
    wy_wt_.setZero(n_, kmax);
    residual_.setZero(max_levels_);
    level_fixed_.reserve(static_cast<std::size_t>(n_));
    level_upper_.reserve(static_cast<std::size_t>(n_));
    z_level_.setZero(n_, n_);
    ju_.setZero(max_rows_, n_);
    mult_.setZero(n_);
    moved_.reserve(static_cast<std::size_t>(n_));
    is_moved_.assign(static_cast<std::size_t>(n_), 0);
    perm_.assign(static_cast<std::size_t>(n_), 0);
    zs_.setZero(n_, n_);
    js_.setZero(n_, max_rows_);
    jt_.setZero(n_ * (max_rows_ + 1));
    q_block_.setZero(n_, n_);
}

double PrioritizedSolver::max_level_gain(const SolverSettings& s) {
    const double eps = s.epsilon;
    const double lam = s.lambda_max;
    if (lam == 0.0) return kInf;
    if (lam >= eps / std::sqrt(2.0)) return 1.0 / eps;
    // sigma / (a sigma^2 + lam^2), a = 1 - lam^2/eps^2, peaks at sigma = lam / sqrt(a) < eps.
    return 1.0 / (2.0 * lam * std::sqrt(1.0 - lam * lam / (eps * eps)));
}

bool PrioritizedSolver::valid(const PrioritizedProblem& p) const {
    if (p.n_variables() != n_ || p.n_rows() > max_rows_ || p.n_levels() > max_levels_) return false;
    for (int j = 0; j < n_; ++j) {
        const double lo = p.step_min()[j];
        const double hi = p.step_max()[j];
        if (std::isnan(lo) || std::isnan(hi) || lo > hi || lo == kInf || hi == -kInf) return false;
    }
    return all_finite(p.stacked_jacobian()) && all_finite(p.stacked_target()) &&
           all_finite(p.stacked_weights()) && !(p.stacked_weights().array() < 0.0).any();
}

// Start from the point of the box nearest to dq = 0; variables with an empty range are fixed.
void PrioritizedSolver::start(const PrioritizedProblem& p) {
    z_.setZero();
    int col = 0;
    for (int j = 0; j < n_; ++j) {
        const double lo = p.step_min()[j];
        const double hi = p.step_max()[j];
        x_[j] = std::min(std::max(0.0, lo), hi);
        fixed_[static_cast<std::size_t>(j)] = (lo == hi) ? 1 : 0;
        if (lo != hi) z_(j, col++) = 1.0;
    }
    off_ = 0;
    r_ = col;
    z_is_identity_ = (col == n_);
    z_permuted_ = false;
}

// The free variables the level's Jacobian moves (a nonzero in their column). A humanoid task
// touches its own chain and the floating base only (a wrist: 14 of 36 variables on HRP-2), and
// a fixed variable's row of Z is exactly zero, so A = W^1/2 J Z needs only these columns of J.
void PrioritizedSolver::find_moved_variables(const Eigen::Ref<const Eigen::MatrixXd>& jac) {
    moved_.clear();
    const Eigen::Index rows = jac.rows();
    const Eigen::Index ld = jac.outerStride();
    for (int j = 0; j < n_; ++j) {
        bool moves = false;
        if (!fixed_[static_cast<std::size_t>(j)]) {
            // Nonzero <=> some bit besides the sign is set (-0.0 counts as zero, as with != 0.0).
            // An OR over the bit patterns vectorizes; a compare per entry is a serial chain.
            const double* col = jac.data() + j * ld;
            std::uint64_t bits = 0;
            for (Eigen::Index a = 0; a < rows; ++a) bits |= std::bit_cast<std::uint64_t>(col[a]);
            moves = (bits & ~(std::uint64_t{1} << 63)) != 0;
        }
        is_moved_[static_cast<std::size_t>(j)] = moves ? 1 : 0;
        if (moves) moved_.push_back(j);
    }
}

// at = A^T = (W^1/2 J Z)^T, rows [0, qr_rows_). With Z = I the basis is reordered first (a
// permutation is still an orthonormal basis of the same space): the moved variables lead, so the
// level's reflectors mix only those columns and its Q is an s x s block (commit_null_space).
// Rows beyond s stay in the factorisation up to min(m, r), so k and the rank test are those of
// the whole R, as without the reordering.
void PrioritizedSolver::fill_projected_jacobian(const PrioritizedProblem& p, int level) {
    const auto jac = p.jacobian(level);
    const int m = m_;
    const int r = r_;
    find_moved_variables(jac);
    const int s = static_cast<int>(moved_.size());
    const auto sqrtw = sqrtw_.head(m);
    compact_level_ = z_is_identity_;
    if (compact_level_) {
        // Z is I (start) or the permutation perm_ of an earlier solve of this level (restored by a
        // release): clear its n ones, not the whole n x n.
        for (int c = 0; c < n_; ++c) z_(z_permuted_ ? perm_[static_cast<std::size_t>(c)] : c, c) = 0.0;
        int c = 0;
        for (int j : moved_) perm_[static_cast<std::size_t>(c++)] = j;
        for (int j = 0; j < n_; ++j)
            if (!is_moved_[static_cast<std::size_t>(j)]) perm_[static_cast<std::size_t>(c++)] = j;
        for (c = 0; c < n_; ++c) z_(perm_[static_cast<std::size_t>(c)], c) = 1.0;
        z_permuted_ = true;
        qr_rows_ = std::max(s, std::min(m, r));
        auto at = at_.topLeftCorner(qr_rows_, m);
        for (c = 0; c < qr_rows_; ++c) at.row(c) = jac.col(perm_[static_cast<std::size_t>(c)]).transpose();
    } else {
        qr_rows_ = r;
        auto at = at_.topLeftCorner(r, m);
        const auto z = z_.middleCols(off_, r);
        if (projected_jacobian_t(jac, moved_.data(), s, z, sqrtw, at, jt_)) return;
        // More than 12 rows (the retarget posture level): A(c, b) = J_c . Z_b over the moved
        // variables, dot products of contiguous columns (Z's rows of the moved variables
        // gathered, s x r, and J's rows, s x m). At these sizes a matrix product spends more on
        // packing than on arithmetic.
        if (2 * s >= n_) {  // most variables move (the CoM): Z's columns as they are, no gather
            auto js = js_.topLeftCorner(n_, m);
            js = jac.transpose();
            for (int c = 0; c < m; ++c)
                for (int b = 0; b < r; ++b) at(b, c) = z.col(b).dot(js.col(c));
        } else {
            auto zs = zs_.topLeftCorner(s, r);
            auto js = js_.topLeftCorner(s, m);
            for (int b = 0; b < r; ++b)
                for (int a = 0; a < s; ++a) zs(a, b) = z(moved_[static_cast<std::size_t>(a)], b);
            for (int c = 0; c < m; ++c)
                for (int a = 0; a < s; ++a) js(a, c) = jac(c, moved_[static_cast<std::size_t>(a)]);
            for (int c = 0; c < m; ++c)
                for (int b = 0; b < r; ++b) at(b, c) = zs.col(b).dot(js.col(c));
        }
    }
    auto at = at_.topLeftCorner(qr_rows_, m);
    for (int c = 0; c < m; ++c) at.col(c) *= sqrtw[c];
}

// The level's step d_ from the current x_ within the free basis Z: the damped least-squares
// solution of min ||A y - e||, A = W^1/2 J Z, e = W^1/2 (dx - J x), then d = Z y.
// A^T = Q [R; 0] (Householder), so A = [R^T 0] Q^T: the last r - k columns of Z Q are exactly the
// null space of A, and the SVD is only needed for the small R^T (m x k).
void PrioritizedSolver::solve_level(const PrioritizedProblem& p, int level) {
    const auto jac = p.jacobian(level);
    const auto target = p.target(level);
    const int m = static_cast<int>(jac.rows());
    m_ = m;
    k_ = 0;
    fast_path_ = true;
    level_damped_ = false;
    compact_level_ = false;
    d_.setZero();
    if (m == 0 || r_ == 0) return;
    const int k = std::min(r_, m);
    k_ = k;

    auto sqrtw = sqrtw_.head(m);
    sqrtw = p.weights(level).cwiseSqrt();
    auto e = e_.head(m);
    matrix_vector(jac, x_, e);
    e = (target - e).cwiseProduct(sqrtw);

    fill_projected_jacobian(p, level);
    const int rows = qr_rows_;
    const auto z = z_.middleCols(off_, r_);
    auto at = at_.topLeftCorner(rows, m);
    householder_qr(at, tau_.head(k));

    auto y = coords_.head(rows);
    y.setZero();
    // The small problem min ||R^T y - e|| + damping. R^T is m x k; with more rows than free
    // variables (m > k: the 12-row wrists or the 30-row posture late in the stack) it is first
    // reduced to a k x k triangle, R^T = Q2 [R2; 0] (Householder), which leaves the minimiser
    // unchanged: ||R^T y - e||^2 = ||R2 y - (Q2^T e)_k||^2 + const, and R2 has the singular values
    // and right singular vectors of R^T. Then, as for a square level: one Cholesky decides whether
    // every singular value clears epsilon (exact triangular solve, nothing damped), else the Jacobi
    // SVD runs on the k x k triangle instead of the m x k block.
    const bool reduce = m > k;
    auto es = qe_.head(m);  // the right-hand side in the triangle's row basis (first k entries)
    es = e;
    if (reduce) {
        auto b = b_.topLeftCorner(m, k);
        for (int j = 0; j < k; ++j)
            for (int c = 0; c < m; ++c) b(c, j) = (c >= j) ? at(j, c) : 0.0;  // R^T
        householder_qr(b, tau2_.head(k));
        apply_qt(b, tau2_.head(k), k, es);
    }
    // The upper triangle the step is solved on: R (then R^T y = e) or R2 (then R2 y = Q2^T e).
    const auto tri = reduce ? b_.topLeftCorner(k, k) : at_.topLeftCorner(k, k);
    if (singular_values_exceed(tri, settings_.epsilon, g_.topLeftCorner(k, k))) {
        // Undamped: exact least squares by forward (R^T) or backward (R2) substitution.
        if (reduce) {
            for (int a = k - 1; a >= 0; --a) {
                double s = es[a];
                for (int c = a + 1; c < k; ++c) s -= tri(a, c) * y[c];
                y[a] = s / tri(a, a);
            }
        } else {
            for (int a = 0; a < k; ++a) {
                double s = es[a];
                for (int c = 0; c < a; ++c) s -= tri(c, a) * y[c];
                y[a] = s / tri(a, a);
            }
        }
    } else {
        // The SVD of the k x k triangle as it stands in the small problem: R^T, or R2.
        auto sq = svd_.topLeftCorner(k, k);
        for (int j = 0; j < k; ++j)
            for (int c = 0; c < k; ++c) sq(c, j) = reduce ? (c <= j ? tri(c, j) : 0.0) : (c >= j ? tri(j, c) : 0.0);
        fast_path_ = false;
        auto v = v_.topLeftCorner(k, k);
        jacobi_svd(sq, v, keep_.head(k));  // keep_ is scratch until the loop below sets it
        double sigma_max = 0.0;
        for (int j = 0; j < k; ++j) sigma_max = std::max(sigma_max, sq.col(j).norm());
        const double eps = settings_.epsilon;
        const double lam2_max = settings_.lambda_max * settings_.lambda_max;
        for (int j = 0; j < k; ++j) {
            const double s = sq.col(j).norm();
            double gain2 = 0.0;  // 1 / (sigma^2 + lambda^2); y gets V diag(gain2) (U Sigma)^T e
            double keep = 0.0;   // weight of this direction in the lower levels' basis
            if (s >= eps) {
                gain2 = 1.0 / (s * s);
            } else if (lam2_max > 0.0) {
                const double ratio = s / eps;
                const double lam2 = (1.0 - ratio * ratio) * lam2_max;
                gain2 = 1.0 / (s * s + lam2);
                // N = I - A^# A along this direction: 1 - s^2/(s^2 + lam^2); the basis keeps its root.
                keep = std::sqrt(lam2 * gain2);
                level_damped_ = true;
            } else if (s > kRankTolerance * sigma_max) {
                gain2 = 1.0 / (s * s);
            } else {
                keep = 1.0;
            }
            keep_[j] = keep;
            work_[j] = gain2 * sq.col(j).dot(es.head(k));
        }
        y.head(k).noalias() = v * work_.head(k);
    }
    apply_q(at, tau_.head(k), k, y);
    matrix_vector(z.leftCols(rows), y, d_);
}

// Ratio test (primal active set, Nocedal & Wright §16.5): take the whole level step when it stays
// in the box, else stop where the first variable reaches its bound and fix that variable there.
bool PrioritizedSolver::take_step(const PrioritizedProblem& p) {
    const Eigen::VectorXd& lo = p.step_min();
    const Eigen::VectorXd& hi = p.step_max();
    int blocking = -1;
    bool upper = false;
    double alpha = 1.0;
    for (int j = 0; j < n_; ++j) {
        const double t = x_[j] + d_[j];
        trial_[j] = t;
        double a = 0.0;
        if (t > hi[j]) {
            a = (hi[j] - x_[j]) / d_[j];
        } else if (t < lo[j]) {
            a = (lo[j] - x_[j]) / d_[j];
        } else {
            continue;
        }
        a = std::min(std::max(a, 0.0), 1.0);
        if (blocking < 0 || a < alpha) {
            alpha = a;
            blocking = j;
            upper = t > hi[j];
        }
    }
    if (blocking < 0) {  // every trial value was compared with its bounds as stored: exact
        x_.swap(trial_);
        return true;
    }
    for (int j = 0; j < n_; ++j) x_[j] = std::min(std::max(x_[j] + alpha * d_[j], lo[j]), hi[j]);
    x_[blocking] = upper ? hi[blocking] : lo[blocking];
    ++report_.clamped_variables;
    fix_variable(blocking, upper);
    return false;
}

// Removes variable j from the free basis: Z <- (Z H)[:, 1:] with H the reflector taking row j of
// Z onto e_0, so no remaining column moves j; its row is then set to exactly zero, which keeps the
// variable bitwise on its bound through every later product. The dropped column (the one
// direction of the old basis that moves j) stays just left of the free columns.
void PrioritizedSolver::fix_variable(int j, bool upper) {
    fixed_[static_cast<std::size_t>(j)] = 1;
    if (r_ == 0) return;
    auto z = z_.middleCols(off_, r_);
    auto c = coords_.head(r_);
    c = z.row(j).transpose();
    if (c.squaredNorm() == 0.0) return;  // j cannot move within the basis anyway: never released
    if (!level_saved_) {
        z_level_.middleCols(off_, r_) = z;
        level_off_ = off_;
        level_r_ = r_;
        level_identity_ = z_is_identity_;
        level_saved_ = true;
    }
    z_is_identity_ = false;
    const double tau = make_householder(c);
    apply_householder_right(z, 0, coords_.segment(1, r_ - 1), tau, work_);
    z.row(j).tail(r_ - 1).setZero();
    level_fixed_.push_back(j);
    level_upper_.push_back(upper ? 1 : 0);
    ++off_;
    --r_;
}

// The level's step was accepted with the bounds it fixed on the way: is each of them still
// wanted? Let U be the dropped columns (U_t moves the t-th fixed variable and none fixed before
// it, so M = U's rows of the fixed variables is lower triangular) and g = J^T W (J x - dx) the
// level's gradient, orthogonal to the free basis at the optimum. D = U M^-1 moves exactly one
// fixed variable by one, and h = D^T g (M^T h = U^T g) is the bound's multiplier (Nocedal &
// Wright §16.5, eq. 16.42): when moving the variable back into its range (+ at a lower bound,
// - at an upper one) lowers the level's error, the bound is released, the free basis rebuilt
// without it and the level solved again. Only bounds fixed by this level are candidates, so a
// higher level's result never changes (strict priority).
bool PrioritizedSolver::release_wrong_sign_bound(const PrioritizedProblem& p, int level) {
    const int count = static_cast<int>(level_fixed_.size());
    if (count == 0) return false;
    const auto jac = p.jacobian(level);
    const int m = static_cast<int>(jac.rows());
    auto res = e_.head(m);  // W (J x - dx)
    res.noalias() = jac * x_;
    res = (res - p.target(level)).cwiseProduct(p.weights(level));
    const auto u = z_.middleCols(off_ - count, count);
    auto ju = ju_.topLeftCorner(m, count);
    ju.noalias() = jac * u;
    auto h = mult_.head(count);
    h.noalias() = ju.transpose() * res;
    for (int a = count - 1; a >= 0; --a) {  // M^T h = U^T g, M^T upper triangular
        double s = h[a];
        for (int b = a + 1; b < count; ++b) s -= u(level_fixed_[std::size_t(b)], a) * h[b];
        h[a] = s / u(level_fixed_[std::size_t(a)], a);
    }
    // Tolerance: the multiplier's size relative to |J D| |W res| (rounding of the products).
    double norm_res = 0.0;
    for (int r = 0; r < m; ++r) norm_res += res[r] * res[r] / std::max(p.weights(level)[r], 1e-300);
    norm_res = std::sqrt(norm_res);
    int release = -1;
    double most = 0.0;
    for (int a = 0; a < count; ++a) {
        const double sign = level_upper_[std::size_t(a)] ? -1.0 : 1.0;
        const double scale = ju.col(a).norm() / std::abs(u(level_fixed_[std::size_t(a)], a)) * norm_res;
        const double descent = sign * h[a];  // derivative of the error into the range
        if (descent < -1e-9 * scale && descent < most) {
            most = descent;
            release = a;
        }
    }
    if (release < 0) return false;
    // Rebuild: the level's starting basis, then every other bound of the level fixed again.
    off_ = level_off_;
    r_ = level_r_;
    z_.middleCols(off_, r_) = z_level_.middleCols(off_, r_);
    z_is_identity_ = level_identity_;
    fixed_[std::size_t(level_fixed_[std::size_t(release)])] = 0;
    level_fixed_.erase(level_fixed_.begin() + release);
    level_upper_.erase(level_upper_.begin() + release);
    const int keep = count - 1;
    for (int t = 0; t < keep; ++t) {  // fix_variable appends: take them from the front
        const int j = level_fixed_.front();
        const bool upper = level_upper_.front() != 0;
        level_fixed_.erase(level_fixed_.begin());
        level_upper_.erase(level_upper_.begin());
        fix_variable(j, upper);
    }
    ++report_.released_variables;
    return true;
}

// After the level's step is accepted: the free basis becomes Z Q's exact null columns plus the
// directions the level damped, each scaled by its keep weight.
void PrioritizedSolver::commit_null_space() {
    if (k_ == 0) return;
    const int r = r_;
    const int k = k_;
    const int rows = qr_rows_;
    auto z = z_.middleCols(off_, r);
    const auto qr = at_.topLeftCorner(rows, m_);
    // The damped directions first, from the old basis: Z Q [v_j; 0] = Z (Q [v_j; 0]), one apply_q
    // on a vector each, so Q's first k columns (the level's range) are never formed.
    int kept = 0;
    if (!fast_path_) {
        for (int j = 0; j < k; ++j) {
            if (keep_[j] == 0.0) continue;
            auto u = coords_.head(rows);
            u.setZero();
            u.head(k) = v_.col(j).head(k);
            apply_q(qr, tau_.head(k), k, u);
            kept_.col(kept).noalias() = z.leftCols(rows) * u;
            kept_.col(kept) *= keep_[j];
            ++kept;
        }
    }
    auto wy_y = wy_y_.topLeftCorner(rows, k);
    auto wy_t = wy_t_.topLeftCorner(k, k);
    if (compact_level_) {
        // Z is the permutation P with the moved variables first: Z Q = P diag(Q_s, I), so only
        // Q_s's null columns Q_s [0; I] are needed: H_0 (H_1 (... H_{k-1} [0; I])), each
        // reflector touching the rows from its own down (LAPACK dorg2r's backward order).
        auto q = q_block_.topLeftCorner(rows, rows - k);
        q.setZero();
        for (int c = 0; c < rows - k; ++c) q(k + c, c) = 1.0;
        for (int j = k - 1; j >= 0; --j) {
            const double t = tau_[j];
            if (t == 0.0) continue;
            const int len = rows - j;
            const double* ess = qr.data() + j * qr.outerStride() + j + 1;
            for (int c = 0; c < rows - k; ++c) {
                double* col = q.data() + c * q.outerStride() + j;
                const double w = t * (col[0] + simd::dot_raw(ess, col + 1, len - 1));
                col[0] -= w;
                simd::axpy_raw(w, ess, col + 1, len - 1);
            }
        }
        for (int c = 0; c < rows - k; ++c)
            for (int a = 0; a < rows; ++a) z(perm_[static_cast<std::size_t>(a)], k + c) = q(a, c);
    } else {
        null_columns_of_zq(qr, tau_.head(k), k, z, wy_y, wy_t, wy_w_.leftCols(k), wy_wt_.leftCols(k));
    }
    z_is_identity_ = false;
    z_.middleCols(off_ + k - kept, kept) = kept_.leftCols(kept);
    off_ += k - kept;
    r_ = r - k + kept;
}

// After a level's step was accepted with bounds it fixed: the steps that keep this level at its
// optimum are all x with J x = J x* inside the box (J x* is unique, the error being strictly convex
// in J x), so the levels below get the null space of the level's whole Jacobian in the basis the
// level started from, not only the part that leaves the fixed variables on their bounds. x stays
// on those bounds; a lower level's step that would push a variable further out is stopped by its
// own ratio test, one that moves it back into its range is allowed. Off by default
// (SolverSettings::reopen_bounds_below: measured worse across the IK's iterations).
// The level is factorised again in that basis (its step, the same, is not taken again).
void PrioritizedSolver::reopen_level_bounds(const PrioritizedProblem& p, int level) {
    off_ = level_off_;
    r_ = level_r_;
    z_.middleCols(off_, r_) = z_level_.middleCols(off_, r_);
    z_is_identity_ = level_identity_;
    for (const int j : level_fixed_) fixed_[static_cast<std::size_t>(j)] = 0;
    level_fixed_.clear();
    level_upper_.clear();
    level_saved_ = false;
    solve_level(p, level);
    ++report_.level_solves;
}

const SolveReport& PrioritizedSolver::solve(const PrioritizedProblem& p) {
    report_ = SolveReport{};
    residual_.setZero();
    if (!valid(p)) {
        x_.setZero();
        residual_.setConstant(kInf);
        report_.status = SolveStatus::invalid_problem;
        return report_;
    }
    start(p);
    int last_with_rows = -1;  // no level below it needs the free basis: its update is skipped
    for (int i = 0; i < p.n_levels(); ++i)
        if (p.level(i).rows > 0) last_with_rows = i;
    for (int i = 0; i < p.n_levels(); ++i) {
        // Each failed ratio test removes one column of the free basis; releases are allowed during
        // the first 2n solves only (against cycling on degenerate bounds), so the loop ends with
        // an accepted step after at most 2n + r_ + 1 solves (r_ = 0 gives d = 0).
        level_fixed_.clear();
        level_upper_.clear();
        level_saved_ = false;
        bool accepted = false;
        for (int attempt = 0; attempt <= 3 * n_ + 1 && !accepted; ++attempt) {
            solve_level(p, i);
            ++report_.level_solves;
            if (!d_.allFinite()) {  // overflow on extreme (finite) input
                start(p);
                residual_.setConstant(kInf);
                report_.status = SolveStatus::invalid_problem;
                return report_;
            }
            accepted = take_step(p) && !(attempt < 2 * n_ && release_wrong_sign_bound(p, i));
        }
        if (accepted && i < last_with_rows) {
            if (settings_.reopen_bounds_below && !level_fixed_.empty()) reopen_level_bounds(p, i);
            commit_null_space();
        }
        if (level_damped_) ++report_.damped_levels;
    }
    for (int i = 0; i < p.n_levels(); ++i) {
        auto e = e_.head(p.level(i).rows);
        matrix_vector(p.jacobian(i), x_, e);
        residual_[i] = (p.target(i) - e).norm();
    }
    if (report_.damped_levels > 0)
        report_.status = SolveStatus::singular;
    else if (report_.clamped_variables > 0)
        report_.status = SolveStatus::limited;
    return report_;
}

}  // namespace mimic::ik
