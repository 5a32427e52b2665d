#include "src/ik/task_level.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace mimic::ik {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

PrioritizedProblem::PrioritizedProblem(int n_variables, int max_rows, int max_levels)
    : jacobian_(Eigen::MatrixXd::Zero(std::max(max_rows, 0), std::max(n_variables, 0))),
      target_(Eigen::VectorXd::Zero(std::max(max_rows, 0))),
      weights_(Eigen::VectorXd::Ones(std::max(max_rows, 0))),
      step_min_(Eigen::VectorXd::Constant(std::max(n_variables, 0), -kInf)),
      step_max_(Eigen::VectorXd::Constant(std::max(n_variables, 0), kInf)),
      max_levels_(std::max(max_levels, 0)) {
    if (n_variables < 0 || max_rows < 0 || max_levels < 0)
        throw std::invalid_argument("PrioritizedProblem: negative size");
    levels_.reserve(static_cast<std::size_t>(max_levels_));
}

void PrioritizedProblem::clear() {
    // Rows past rows_used_ are kept zero, so add_level need not zero its Jacobian rows: zeroing a
    // few rows of a column-major matrix is one small memset per column, here once per refill.
    jacobian_.topRows(rows_used_).setZero();
    levels_.clear();
    rows_used_ = 0;
    step_min_.setConstant(-kInf);
    step_max_.setConstant(kInf);
}

int PrioritizedProblem::add_level(int rows) {
    if (rows < 0 || rows_used_ + rows > max_rows() || n_levels() >= max_levels_)
        throw std::length_error("PrioritizedProblem: level of " + std::to_string(rows) +
                                " rows exceeds the capacity (" + std::to_string(max_rows()) +
                                " rows, " + std::to_string(max_levels_) + " levels)");
    levels_.push_back({rows_used_, rows});  // its Jacobian rows are zero already (clear())
    target_.segment(rows_used_, rows).setZero();
    weights_.segment(rows_used_, rows).setOnes();
    rows_used_ += rows;
    return n_levels() - 1;
}

Eigen::Block<Eigen::MatrixXd> PrioritizedProblem::jacobian(int i) {
    const TaskLevel& l = level(i);
    return jacobian_.middleRows(l.first_row, l.rows);
}
Eigen::Block<const Eigen::MatrixXd> PrioritizedProblem::jacobian(int i) const {
    const TaskLevel& l = level(i);
    return jacobian_.middleRows(l.first_row, l.rows);
}
Eigen::VectorBlock<Eigen::VectorXd> PrioritizedProblem::target(int i) {
    const TaskLevel& l = level(i);
    return target_.segment(l.first_row, l.rows);
}
Eigen::VectorBlock<const Eigen::VectorXd> PrioritizedProblem::target(int i) const {
    const TaskLevel& l = level(i);
    return target_.segment(l.first_row, l.rows);
}
Eigen::VectorBlock<Eigen::VectorXd> PrioritizedProblem::weights(int i) {
    const TaskLevel& l = level(i);
    return weights_.segment(l.first_row, l.rows);
}
Eigen::VectorBlock<const Eigen::VectorXd> PrioritizedProblem::weights(int i) const {
    const TaskLevel& l = level(i);
    return weights_.segment(l.first_row, l.rows);
}

void set_step_bounds(PrioritizedProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& q_min,
                     const Eigen::Ref<const Eigen::VectorXd>& q_max,
                     const Eigen::Ref<const Eigen::VectorXd>& v_max, double dt, int base_dofs) {
    const int joints = problem.n_variables() - base_dofs;
    if (base_dofs < 0 || joints < 0 || q.size() != joints || q_min.size() != joints ||
        q_max.size() != joints || v_max.size() != joints)
        throw std::invalid_argument("set_step_bounds: sizes do not match the problem");
    Eigen::VectorXd& lo = problem.step_min();
    Eigen::VectorXd& hi = problem.step_max();
    lo.head(base_dofs).setConstant(-kInf);
    hi.head(base_dofs).setConstant(kInf);
    for (int j = 0; j < joints; ++j) {
        const double reach = v_max[j] * dt;  // the farthest one step can move the joint
        double l = std::max(q_min[j] - q[j], -reach);
        double h = std::min(q_max[j] - q[j], reach);
        if (l > h) {  // outside the range by more than one step: head back at full speed
            l = h = (q[j] < q_min[j]) ? reach : -reach;
        }
        lo[base_dofs + j] = l;
        hi[base_dofs + j] = h;
    }
}

}  // namespace mimic::ik
