#pragma once
// Strict-priority damped least squares with exact step bounds (docs/ik-solver.md).
//
// Level i minimises ||W_i^1/2 (J_i dq - dx_i)|| over the steps that keep every higher level at
// its optimum (Siciliano & Slotine 1991, recursive form; null spaces from Householder QR as in
// Escande, Mansard & Wieber 2014). Damping acts only on the singular directions of the projected
// Jacobian below epsilon, lambda^2 = (1 - (sigma/epsilon)^2) lambda_max^2 (Maciejewski & Klein
// 1988; KDL's ChainIkSolverVel_wdls applies it to sigma_min). Bounds dq_min <= dq <= dq_max are
// inequalities of the top priority handled inside each level by a primal active set: a level's
// step that would cross a bound is cut where the first variable reaches it (ratio test), that
// variable is fixed exactly on its bound for this level and all lower ones, and the level is
// re-solved in what is left (the clamping of Baerlocher & Boulic 2004, done at the priority of
// the level that hits the bound, so lower levels never undo higher ones).
//
// Allocation: everything at construction; solve() allocates nothing. Deterministic: sequential
// plain loops, no threads, so the same input gives bitwise the same output.
#include <vector>

#include <Eigen/Core>

#include "src/ik/task_level.hpp"

namespace mimic::ik {

struct SolverSettings {
    double epsilon = 0.05;     ///< singular value below which damping acts (task units per rad)
    double lambda_max = 0.02;  ///< damping at a singular value of 0; 0 = plain pseudo-inverse
    /// true: a bound that a level's step ran into stays an inequality for the levels below: they
    /// may move the variable back into its range within the level's null space (the lexicographic
    /// optimum's exact feasible set). false (the default): the variable stays fixed on its bound for
    /// every lower level (the clamping of Baerlocher & Boulic 2004), a subset of that set. Measured
    /// in docs/retarget.md: exact on a single solve, but across the IK's iterations the released
    /// variables make the character validation's arm normals 5x worse (0.016 -> 0.079) and hrp2's
    /// wrists on cmu_02_05 16 / 23 -> 37 / 27 mm, so it is off.
    bool reopen_bounds_below = false;
};

enum class SolveStatus {
    converged,       ///< no bound stopped the step, no damping acted
    limited,         ///< at least one variable was stopped on a bound (no damping acted)
    singular,        ///< damping acted on at least one level (bounds may also have acted)
    invalid_problem  ///< non-finite input, negative weight, empty box or sizes beyond capacity
};

struct SolveReport {
    SolveStatus status = SolveStatus::converged;
    int clamped_variables = 0;  ///< variables fixed on a bound (a released one counts again if re-fixed)
    int released_variables = 0; ///< bounds released because their multiplier had the wrong sign
    int damped_levels = 0;      ///< levels whose projected Jacobian had sigma < epsilon
    int level_solves = 0;       ///< level least-squares solves: one per level plus one per clamp
};

class PrioritizedSolver {
public:
    /// Buffers for n_variables unknowns, max_rows stacked rows, max_levels levels.
    /// Throws std::invalid_argument for epsilon <= 0, lambda_max < 0 or negative sizes.
    PrioritizedSolver(int n_variables, int max_rows, int max_levels, SolverSettings settings = {});

    /// Solves the problem; the step is step() afterwards. No allocation.
    const SolveReport& solve(const PrioritizedProblem& problem);

    const Eigen::VectorXd& step() const { return x_; }
    const SolveReport& report() const { return report_; }
    /// ||dx_i - J_i dq|| (unweighted) of level i after the last solve.
    double residual_norm(int level) const { return residual_[level]; }
    const SolverSettings& settings() const { return settings_; }

    /// Largest gain ||y|| / ||e|| of one level's damped inverse over all singular values
    /// (infinite when lambda_max = 0): sup of 1/sigma above epsilon and of
    /// sigma / (sigma^2 + lambda^2) below it, = 1 / (2 lambda_max sqrt(1 - lambda_max^2/epsilon^2))
    /// when lambda_max < epsilon / sqrt(2), else 1 / epsilon.
    static double max_level_gain(const SolverSettings& settings);

private:
    bool valid(const PrioritizedProblem& problem) const;
    void start(const PrioritizedProblem& problem);
    void solve_level(const PrioritizedProblem& problem, int level);
    bool take_step(const PrioritizedProblem& problem);
    void fix_variable(int j, bool upper);
    bool release_wrong_sign_bound(const PrioritizedProblem& problem, int level);
    void commit_null_space();
    void reopen_level_bounds(const PrioritizedProblem& problem, int level);
    void find_moved_variables(const Eigen::Ref<const Eigen::MatrixXd>& jac);
    void fill_projected_jacobian(const PrioritizedProblem& problem, int level);

    SolverSettings settings_;
    int n_ = 0;
    int max_rows_ = 0;
    int max_levels_ = 0;

    // Basis of the steps still free: columns [off_, off_ + r_) of z_. Column-scaled (weights
    // below 1) along directions a damped level only partly used; a fixed variable's row is 0.
    Eigen::MatrixXd z_;
    int off_ = 0;
    int r_ = 0;
    std::vector<unsigned char> fixed_;
    bool z_is_identity_ = true;  // no variable fixed and no level committed yet: Z = I
    bool z_permuted_ = false;    // ... up to the column order perm_ (the first level's compact fill)

    // Bounds the current level fixed, in order: the column each one dropped from the free basis
    // stays at off_ - count + t (t-th fix), so they can be released. The free basis as the level
    // found it is kept (copied at the level's first fix) to rebuild it on a release.
    std::vector<int> level_fixed_;
    std::vector<unsigned char> level_upper_;
    Eigen::MatrixXd z_level_;
    int level_off_ = 0;
    int level_r_ = 0;
    bool level_identity_ = true;
    bool level_saved_ = false;
    Eigen::MatrixXd ju_;       // J times the dropped columns
    Eigen::VectorXd mult_;     // multipliers of the level's bounds

    // Blocked (WY) update of Z: reflector vectors, triangular factor, products.
    Eigen::MatrixXd wy_y_;
    Eigen::MatrixXd wy_t_;
    Eigen::MatrixXd wy_w_;
    Eigen::MatrixXd wy_wt_;

    Eigen::VectorXd x_;       // the step so far
    Eigen::VectorXd d_;       // the current level's step
    Eigen::VectorXd trial_;   // x_ + d_
    Eigen::VectorXd work_;    // n scratch
    Eigen::VectorXd coords_;  // step in basis coordinates

    // Current level: A^T = (W^1/2 J Z)^T factorised in place as Q [R; 0].
    Eigen::MatrixXd at_;
    Eigen::VectorXd tau_;
    Eigen::VectorXd e_;      // W^1/2 (dx - J x)
    Eigen::VectorXd sqrtw_;
    Eigen::MatrixXd b_;      // R^T (m x k) when m > k, then Q2 R2 in place
    Eigen::VectorXd tau2_;   // R^T's reflectors
    Eigen::VectorXd qe_;     // e, then Q2^T e
    Eigen::MatrixXd svd_;    // the k x k triangle, then U Sigma (damped path)
    Eigen::MatrixXd v_;      // right singular vectors of the triangle (= those of R^T)
    Eigen::MatrixXd g_;      // Cholesky scratch
    Eigen::VectorXd keep_;   // per singular direction: weight it keeps in the free basis
    Eigen::MatrixXd kept_;   // damped directions handed to the lower levels
    int m_ = 0;
    int k_ = 0;
    // Basis columns the level's reflectors act on: the leading qr_rows_ of the free basis. With
    // Z = I (first level) the basis is first permuted so the variables the level moves lead
    // (perm_), and its Q is formed on that block alone (compact_level_).
    int qr_rows_ = 0;
    bool compact_level_ = false;
    std::vector<int> moved_;          // free variables with a nonzero column in the level's J
    std::vector<unsigned char> is_moved_;
    std::vector<int> perm_;           // Z = I's columns reordered: moved variables first
    Eigen::MatrixXd zs_;              // Z's rows of the moved variables (s x r)
    Eigen::MatrixXd js_;              // J's columns of the moved variables, transposed (s x m)
    Eigen::VectorXd jt_;              // the same, padded to an even row count (projected_jacobian_t)
    Eigen::MatrixXd q_block_;         // Q on the compact block (s x s)
    bool fast_path_ = true;
    bool level_damped_ = false;

    Eigen::VectorXd residual_;
    SolveReport report_;
};

}  // namespace mimic::ik
