#pragma once
// A prioritized inverse-kinematics problem on plain matrices: ordered task levels (Jacobian rows,
// desired task velocity, row weights) and per-variable bounds on the step. The solver solves it
// without knowing which task wrote which row (TSID's split: tasks fill rows, solvers solve).
//
// Variables: the step dq of the configuration, 6 floating-base variables first, then the joints
// (the order the robot model uses). Storage is allocated once at construction; clear() and
// add_level() reuse it, so a problem can be refilled every frame without allocating.
#include <vector>

#include <Eigen/Core>

namespace mimic::ik {

/// One priority level: rows [first_row, first_row + rows) of the problem's stacked matrices.
struct TaskLevel {
    int first_row = 0;
    int rows = 0;
};

class PrioritizedProblem {
public:
    /// Room for n_variables unknowns, max_rows stacked rows and max_levels levels.
    PrioritizedProblem(int n_variables, int max_rows, int max_levels);

    /// Removes every level and makes every variable unbounded. No allocation.
    void clear();
    /// Appends a level of `rows` rows (Jacobian and target zero, weights one) below the existing
    /// ones and returns its index. Throws std::length_error beyond the constructor's capacity.
    int add_level(int rows);

    int n_variables() const { return static_cast<int>(step_min_.size()); }
    int n_levels() const { return static_cast<int>(levels_.size()); }
    int n_rows() const { return rows_used_; }
    int max_rows() const { return static_cast<int>(target_.size()); }
    int max_levels() const { return max_levels_; }
    const TaskLevel& level(int i) const { return levels_[static_cast<std::size_t>(i)]; }

    /// J_i (rows x n): the task Jacobian of level i.
    Eigen::Block<Eigen::MatrixXd> jacobian(int i);
    Eigen::Block<const Eigen::MatrixXd> jacobian(int i) const;
    /// dx_i: the desired task velocity times the step (usually gain * task error).
    Eigen::VectorBlock<Eigen::VectorXd> target(int i);
    Eigen::VectorBlock<const Eigen::VectorXd> target(int i) const;
    /// w_i >= 0: level i minimises sum_r w_r (J_i dq - dx_i)_r^2.
    Eigen::VectorBlock<Eigen::VectorXd> weights(int i);
    Eigen::VectorBlock<const Eigen::VectorXd> weights(int i) const;

    /// dq_min <= dq <= dq_max, per variable; -inf / +inf for unbounded.
    Eigen::VectorXd& step_min() { return step_min_; }
    Eigen::VectorXd& step_max() { return step_max_; }
    const Eigen::VectorXd& step_min() const { return step_min_; }
    const Eigen::VectorXd& step_max() const { return step_max_; }

private:
    Eigen::MatrixXd jacobian_;
    Eigen::VectorXd target_;
    Eigen::VectorXd weights_;
    Eigen::VectorXd step_min_;
    Eigen::VectorXd step_max_;
    std::vector<TaskLevel> levels_;  // capacity reserved at construction
    int max_levels_ = 0;
    int rows_used_ = 0;
};

/// Step bounds from joint limits over one step of dt seconds, for every joint j:
///   dq_min = max(q_min - q, -v_max dt),  dq_max = min(q_max - q, v_max dt),
/// and the first base_dofs variables (the floating base) unbounded. A joint already outside its
/// range by more than one step can bring back gets dq_min = dq_max = the step towards the range
/// at full speed, so the box is never empty. q, q_min, q_max, v_max: joints only (n - base_dofs).
void set_step_bounds(PrioritizedProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& q_min,
                     const Eigen::Ref<const Eigen::VectorXd>& q_max,
                     const Eigen::Ref<const Eigen::VectorXd>& v_max, double dt, int base_dofs = 6);

}  // namespace mimic::ik
