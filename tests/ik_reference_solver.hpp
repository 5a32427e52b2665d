#pragma once
// The naive prioritized solver, written as plainly as the textbook, to check and time
// mimic::ik::PrioritizedSolver against: Siciliano & Slotine (1991) recursive form with explicit
// n x n null-space projectors and Eigen's JacobiSVD for every pseudo-inverse,
//   N_0 = I,  Jh_i = J_i N_{i-1},  dq_i = dq_{i-1} + Jh_i^+ (dx_i - J_i dq_{i-1}),
//   N_i = N_{i-1} - Jh_i^+ Jh_i.
// No bounds. Allocates freely. With `damping`, the pseudo-inverse is damped per singular value
// exactly as the solver does (sigma / (sigma^2 + lambda^2), lambda^2 = (1 - (sigma/eps)^2)
// lambda_max^2 below eps); only meaningful for one level, where both agree.
#include <algorithm>
#include <optional>

#include <Eigen/Dense>

#include "src/ik/prioritized_solver.hpp"
#include "src/ik/task_level.hpp"

namespace mimic::test {

inline Eigen::MatrixXd reference_pinv(const Eigen::MatrixXd& a,
                                      const std::optional<mimic::ik::SolverSettings>& damping) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd& s = svd.singularValues();
    const double smax = s.size() > 0 ? s[0] : 0.0;
    Eigen::VectorXd inv = Eigen::VectorXd::Zero(s.size());
    for (Eigen::Index j = 0; j < s.size(); ++j) {
        if (damping && s[j] < damping->epsilon) {
            const double ratio = s[j] / damping->epsilon;
            const double lam2 = (1.0 - ratio * ratio) * damping->lambda_max * damping->lambda_max;
            inv[j] = s[j] / (s[j] * s[j] + lam2);
        } else if (s[j] > 1e-9 * std::max(1.0, smax)) {  // O(1) problems: rank 1e-9 absolute
            inv[j] = 1.0 / s[j];
        }
    }
    return svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
}

inline Eigen::VectorXd reference_prioritized_step(
    const mimic::ik::PrioritizedProblem& p,
    const std::optional<mimic::ik::SolverSettings>& damping = std::nullopt) {
    const int n = p.n_variables();
    Eigen::MatrixXd projector = Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd dq = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < p.n_levels(); ++i) {
        const Eigen::VectorXd w = p.weights(i).cwiseSqrt();
        const Eigen::MatrixXd jac = w.asDiagonal() * p.jacobian(i);
        const Eigen::VectorXd dx = w.asDiagonal() * p.target(i);
        const Eigen::MatrixXd projected = jac * projector;
        const Eigen::MatrixXd pinv = reference_pinv(projected, damping);
        dq += pinv * (dx - jac * dq);
        projector -= pinv * projected;
    }
    return dq;
}

}  // namespace mimic::test
