#pragma once
// Tasks of the stack (REFERENCE.md §3): each knows its error e(q) and its Jacobian, and fills the
// rows of one level of a PrioritizedProblem from the robot's frame and CoM Jacobians.
//
// Conventions. Variables are the robot's velocity coordinates v (nv = 6 + joints, world-aligned
// base, src/robot/robot_model.hpp), so a step dq of the solver is integrated with
// robot::integrate(q, dq). Errors are "target minus current" and a task's Jacobian J is the
// Jacobian of the current feature, J = -de/dv, so a level J dq = gain * e removes the fraction
// `gain` of the error in one step (first order): e(q (+) dq) ~ e - J dq = (1 - gain) e.
//
// Axis selection: bit r of `rows` keeps row r of the task (e.g. 0b000111 keeps the position of a
// 6D pose); the level gets the kept rows in order. Preconditions: forward_kinematics and
// compute_joint_jacobians for q (and center_of_mass for the CoM task) have been called on data.
// No allocation after construction.
#include <cstdint>

#include <Eigen/Core>

#include "src/ik/task_level.hpp"
#include "src/robot/robot_data.hpp"
#include "src/robot/robot_model.hpp"
#include "src/robot/spatial.hpp"

namespace mimic::ik {

class Task {
public:
    virtual ~Task() = default;

    double gain = 1.0;              ///< fraction of the error removed per step, (0, 1]
    std::uint64_t rows = ~0ULL;     ///< axis selection: bit r keeps row r (rows >= 64: kept iff all bits set)

    /// Rows the task puts in a level (the selected ones).
    int dimension() const;
    /// Selected error e (dimension()) and Jacobian J = -de/dv (dimension() x nv) at q.
    void compute(const robot::RobotModel& model, const robot::RobotData& data,
                 const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::MatrixXd> jacobian,
                 Eigen::Ref<Eigen::VectorXd> error);
    /// Writes rows [first_row, first_row + dimension()) of level `level`: J and gain * e. Several
    /// tasks can share a level (both feet in one level of 12 rows).
    void fill(const robot::RobotModel& model, const robot::RobotData& data,
              const Eigen::Ref<const Eigen::VectorXd>& q, PrioritizedProblem& problem, int level,
              int first_row = 0);

protected:
    Task(int full_rows, int nv);
    /// All rows (full_rows): error into full_error_, Jacobian into full_jacobian_.
    virtual void compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q) = 0;

    Eigen::MatrixXd full_jacobian_;
    Eigen::VectorXd full_error_;
    Eigen::Matrix<double, 6, Eigen::Dynamic> frame_jacobian_;  // 6 x nv scratch
};

/// 6D pose of a frame: e = [p_target - p; log(R_target R^T)] (world), J = [J_lin; Jr^-1(e_rot) J_ang]
/// with Jr^-1 the inverse right Jacobian of SO(3) (exact derivative of the log map).
class PoseTask : public Task {
public:
    PoseTask(const robot::RobotModel& model, int frame, const robot::SE3& target = {});
    int frame;
    robot::SE3 target;

protected:
    void compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& q) override;
};

/// Position of a frame's origin: e = p_target - p (world), J = J_lin.
class PositionTask : public Task {
public:
    PositionTask(const robot::RobotModel& model, int frame, const Eigen::Vector3d& target = Eigen::Vector3d::Zero());
    int frame;
    Eigen::Vector3d target;

protected:
    void compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& q) override;
};

/// How an orientation-vector task writes its rows.
enum class OrientationVectorRows {
    world,        ///< 3 rows, e = V_target x V in world axes (rank 2: V_target^T J = 0)
    target_plane  ///< 2 rows, the same e and J in a basis (b1, b2) of the plane orthogonal to V_target
};

/// Orientation vector (the thesis's head, chest, waist tasks): V = R axis (axis fixed in the frame),
/// e = V_target x V, dV/dt = w x V, so J = [V_target]x [V]x J_ang (3 rows, rank 2). Past 90 deg the
/// error's size is 2 - sin(theta) instead (tasks.cpp), so that no step ends at V = -V_target.
///
/// target_plane: e is orthogonal to V_target, and so is every column of J (J = [V_target]x ...),
/// so with B = [b1 b2] an orthonormal basis of that plane, ||J dq - e|| = ||B^T J dq - B^T e|| for
/// every dq: the 2 rows B^T J, B^T e have the same least-squares solution, singular values and
/// damping as the 3 world rows, with one row fewer and full rank (the solver's cheap undamped path
/// instead of a rank-deficient 3 x 3 SVD). B depends on V_target only, so J is still -de/dv.
/// Row weights then act on b1 and b2, not on the world axes.
class OrientationVectorTask : public Task {
public:
    OrientationVectorTask(const robot::RobotModel& model, int frame, const Eigen::Vector3d& axis,
                          const Eigen::Vector3d& target, OrientationVectorRows form = OrientationVectorRows::world);
    int frame;
    Eigen::Vector3d axis;    ///< unit vector in the frame
    Eigen::Vector3d target;  ///< unit vector in the world
    const OrientationVectorRows form;

    /// Rows 0 and 1 of the result: an orthonormal basis (b1, b2) of the plane orthogonal to v
    /// (any nonzero v; for v = 0 the world x-y plane), b1 x b2 along v.
    static Eigen::Matrix<double, 2, 3> plane_basis(const Eigen::Vector3d& v);

protected:
    void compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& q) override;
};

/// CoM ground projection: e = c_target - (com_x, com_y), J = first two rows of the CoM Jacobian.
class ComGroundTask : public Task {
public:
    explicit ComGroundTask(const robot::RobotModel& model, const Eigen::Vector2d& target = Eigen::Vector2d::Zero());
    Eigen::Vector2d target;

protected:
    void compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& q) override;
    Eigen::Matrix<double, 3, Eigen::Dynamic> com_jacobian_;
};

/// Joint posture: e = q_target - q_joints, J = [0 I] (one row per joint; `rows` picks joints).
class PostureTask : public Task {
public:
    PostureTask(const robot::RobotModel& model, const Eigen::VectorXd& target);
    Eigen::VectorXd target;  ///< one entry per joint

protected:
    void compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& q) override;
};

/// log of a rotation matrix: the rotation vector (angle in [0, pi]).
Eigen::Vector3d log_so3(const Eigen::Matrix3d& r);
/// Inverse right Jacobian of SO(3): d log(R exp([d]x)) / dd at d = 0 (Barfoot, "State Estimation
/// for Robotics", 2017, eq. 7.77a written for the right Jacobian).
Eigen::Matrix3d inverse_right_jacobian_so3(const Eigen::Vector3d& phi);

}  // namespace mimic::ik
