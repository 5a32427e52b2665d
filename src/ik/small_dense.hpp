#pragma once
// The dense kernels the prioritized solver runs on its preallocated buffers: Householder QR,
// applying its Q, and a one-sided Jacobi SVD. Plain loops on Eigen blocks, no temporaries and no
// allocation (Eigen's own decompositions resize their members when the size changes from one call
// to the next, which every level of a stack does). Sequential and branch-for-branch repeatable,
// so the same input gives bitwise the same output.
//
// Householder convention (Golub & Van Loan, "Matrix Computations", 4th ed., §5.1; LAPACK dlarfg):
// H = I - tau v v^T with v = [1; essential], H x = beta e_0.
#include <Eigen/Core>

namespace mimic::ik {

/// Turns x into its reflector in place: x[0] = beta, x[1..] = essential part; returns tau.
double make_householder(Eigen::Ref<Eigen::VectorXd> x);

/// QR of a (rows x cols) in place: k = min(rows, cols) reflectors, R in the upper triangle,
/// reflector j's essential part below the diagonal of column j, tau[j] its factor.
void householder_qr(Eigen::Ref<Eigen::MatrixXd> a, Eigen::Ref<Eigen::VectorXd> tau);

/// y <- Q y with Q = H_0 H_1 ... H_{k-1} from householder_qr (y has qr.rows() entries).
void apply_q(const Eigen::Ref<const Eigen::MatrixXd>& qr, const Eigen::Ref<const Eigen::VectorXd>& tau,
             int k, Eigen::Ref<Eigen::VectorXd> y);

/// y <- Q^T y = H_{k-1} ... H_1 H_0 y (the reflectors are symmetric), y has qr.rows() entries.
void apply_qt(const Eigen::Ref<const Eigen::MatrixXd>& qr, const Eigen::Ref<const Eigen::VectorXd>& tau,
              int k, Eigen::Ref<Eigen::VectorXd> y);

/// z <- z H with H the reflector (tau, v = [1; essential]) acting on columns first.. of z;
/// work has z.rows() entries.
void apply_householder_right(Eigen::Ref<Eigen::MatrixXd> z, int first,
                             const Eigen::Ref<const Eigen::VectorXd>& essential, double tau,
                             Eigen::Ref<Eigen::VectorXd> work);

/// The compact WY form of Q = H_0 ... H_{k-1} = I - Y T Y^T (dlarft): y (qr.rows() x k) unit
/// lower trapezoidal, t (k x k) upper triangular.
void form_wy(const Eigen::Ref<const Eigen::MatrixXd>& qr, const Eigen::Ref<const Eigen::VectorXd>& tau, int k,
             Eigen::Ref<Eigen::MatrixXd> y, Eigen::Ref<Eigen::MatrixXd> t);

/// z[:, k:] <- (z Q)[:, k:], the columns of z Q past the reflectors' range (the null space of a
/// level), from the compact WY form (Schreiber & Van Loan 1989): z Q = z - ((z Y) T) Y^T; z[:, :k]
/// is left as it was. Scratch: y (qr.rows() x k), t (k x k), w and wt (z.rows() x k).
void null_columns_of_zq(const Eigen::Ref<const Eigen::MatrixXd>& qr,
                        const Eigen::Ref<const Eigen::VectorXd>& tau, int k, Eigen::Ref<Eigen::MatrixXd> z,
                        Eigen::Ref<Eigen::MatrixXd> y, Eigen::Ref<Eigen::MatrixXd> t,
                        Eigen::Ref<Eigen::MatrixXd> w, Eigen::Ref<Eigen::MatrixXd> wt);

/// at(b, c) = sqrt(w_c) sum_a jac(c, moved[a]) z(moved[a], b) for b < z.cols(), c < jac.rows():
/// A^T = (W^1/2 J Z)^T when jac is zero outside the s moved columns. Returns false (nothing
/// written) for more than 12 rows or a scratch shorter than (rows + 1) * s.
bool projected_jacobian_t(const Eigen::Ref<const Eigen::MatrixXd>& jac, const int* moved, int s,
                          const Eigen::Ref<const Eigen::MatrixXd>& z, const Eigen::Ref<const Eigen::VectorXd>& sqrtw,
                          Eigen::Ref<Eigen::MatrixXd> at, Eigen::Ref<Eigen::VectorXd> scratch);

/// y = a x (a column-major, y with a.rows() entries, not aliasing x). No allocation.
void matrix_vector(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::VectorXd>& x,
                   Eigen::Ref<Eigen::VectorXd> y);

/// True when every entry is finite (x * 0 is 0 for finite x, NaN otherwise; never overflows).
bool all_finite(const Eigen::Ref<const Eigen::MatrixXd>& a);

/// One-sided Jacobi SVD (Hestenes 1958; Demmel & Veselic 1992, high relative accuracy) of b
/// (rows >= cols): rotates the columns of b until they are orthogonal, so that on return
/// b = U diag(sigma) (column j has norm sigma_j) and the input equals b v^T, v orthogonal
/// (cols x cols, overwritten). norms: scratch of at least cols entries (the squared column norms).
/// Returns the number of sweeps.
int jacobi_svd(Eigen::Ref<Eigen::MatrixXd> b, Eigen::Ref<Eigen::MatrixXd> v, Eigen::Ref<Eigen::VectorXd> norms);

/// True when every singular value of the upper-triangular square r exceeds eps: Cholesky of
/// r r^T - eps^2 I succeeds with positive pivots. g: scratch of r's size.
bool singular_values_exceed(const Eigen::Ref<const Eigen::MatrixXd>& r, double eps,
                            Eigen::Ref<Eigen::MatrixXd> g);

}  // namespace mimic::ik
