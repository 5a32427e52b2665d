#include "src/ik/tasks.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "src/robot/center_of_mass.hpp"
#include "src/robot/frame_jacobian.hpp"

namespace mimic::ik {

namespace {
// Rows past 63 (a posture task of a character with 90 joints) have no bit: they are kept when
// every bit is set, the default "all rows".
bool selected(std::uint64_t rows, int r) { return r < 64 ? ((rows >> r) & 1ULL) != 0 : rows == ~0ULL; }

void check_frame(const robot::RobotModel& model, int frame) {
    if (frame < 0 || frame >= static_cast<int>(model.frames.size()))
        throw std::invalid_argument(model.source + ": task frame index " + std::to_string(frame) + " out of range");
}
}  // namespace

Eigen::Vector3d log_so3(const Eigen::Matrix3d& r) {
    const Eigen::AngleAxisd aa(r);  // via the quaternion: stable near 0 and pi
    return aa.angle() * aa.axis();
}

Eigen::Matrix3d inverse_right_jacobian_so3(const Eigen::Vector3d& phi) {
    const double theta = phi.norm();
    const Eigen::Matrix3d k = robot::skew(phi);
    // I + 1/2 [phi]x + (1/theta^2 - (1 + cos theta) / (2 theta sin theta)) [phi]x^2; the
    // coefficient tends to 1/12 + theta^2/720 at 0 (Taylor), used below 1e-4 rad.
    const double c = theta < 1e-4 ? 1.0 / 12.0 + theta * theta / 720.0
                                  : 1.0 / (theta * theta) - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
    return Eigen::Matrix3d::Identity() + 0.5 * k + c * k * k;
}

Task::Task(int full_rows, int nv)
    : full_jacobian_(Eigen::MatrixXd::Zero(full_rows, nv)),
      full_error_(Eigen::VectorXd::Zero(full_rows)),
      frame_jacobian_(Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, nv)) {
}

int Task::dimension() const {
    int d = 0;
    for (int r = 0; r < full_error_.size(); ++r) d += selected(rows, r) ? 1 : 0;
    return d;
}

void Task::compute(const robot::RobotModel& model, const robot::RobotData& data,
                   const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::MatrixXd> jacobian,
                   Eigen::Ref<Eigen::VectorXd> error) {
    if (jacobian.rows() != dimension() || error.size() != dimension() || jacobian.cols() != full_jacobian_.cols())
        throw std::invalid_argument("Task::compute: output sizes do not match the selected rows");
    compute_full(model, data, q);
    if (jacobian.rows() == full_jacobian_.rows()) {  // every row selected: one block copy
        jacobian = full_jacobian_;
        error = full_error_;
        return;
    }
    int out = 0;
    for (int r = 0; r < full_error_.size(); ++r) {
        if (!selected(rows, r)) continue;
        jacobian.row(out) = full_jacobian_.row(r);
        error[out] = full_error_[r];
        ++out;
    }
}

void Task::fill(const robot::RobotModel& model, const robot::RobotData& data,
                const Eigen::Ref<const Eigen::VectorXd>& q, PrioritizedProblem& problem, int level,
                int first_row) {
    const int d = dimension();
    if (first_row < 0 || first_row + d > problem.level(level).rows)
        throw std::invalid_argument("Task::fill: the task's rows do not fit in the level");
    auto target = problem.target(level).segment(first_row, d);
    compute(model, data, q, problem.jacobian(level).middleRows(first_row, d), target);
    target *= gain;
}

PoseTask::PoseTask(const robot::RobotModel& model, int frame_index, const robot::SE3& target_pose)
    : Task(6, model.nv), frame(frame_index), target(target_pose) {
    check_frame(model, frame);
}

void PoseTask::compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                            const Eigen::Ref<const Eigen::VectorXd>&) {
    robot::frame_jacobian(model, data, frame, frame_jacobian_);
    const robot::SE3& pose = data.oMf[static_cast<std::size_t>(frame)];
    const Eigen::Vector3d phi = log_so3(target.R * pose.R.transpose());
    full_error_.head<3>() = target.p - pose.p;
    full_error_.tail<3>() = phi;
    // d/dt log(R_t R^T) = -Jr^-1(phi) w (R_t R^T moves by exp(-[w]x dt) on the right).
    full_jacobian_.topRows(3) = frame_jacobian_.topRows(3);
    full_jacobian_.bottomRows(3).noalias() = inverse_right_jacobian_so3(phi) * frame_jacobian_.bottomRows(3);
}

PositionTask::PositionTask(const robot::RobotModel& model, int frame_index, const Eigen::Vector3d& target_position)
    : Task(3, model.nv), frame(frame_index), target(target_position) {
    check_frame(model, frame);
}

void PositionTask::compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                                const Eigen::Ref<const Eigen::VectorXd>&) {
    robot::frame_jacobian(model, data, frame, frame_jacobian_);
    full_error_ = target - data.oMf[static_cast<std::size_t>(frame)].p;
    full_jacobian_ = frame_jacobian_.topRows(3);
}

OrientationVectorTask::OrientationVectorTask(const robot::RobotModel& model, int frame_index,
                                             const Eigen::Vector3d& frame_axis, const Eigen::Vector3d& target_vector,
                                             OrientationVectorRows rows_form)
    : Task(rows_form == OrientationVectorRows::world ? 3 : 2, model.nv), frame(frame_index), axis(frame_axis),
      target(target_vector), form(rows_form) {
    check_frame(model, frame);
}

Eigen::Matrix<double, 2, 3> OrientationVectorTask::plane_basis(const Eigen::Vector3d& v) {
    const double norm = v.norm();
    Eigen::Matrix<double, 2, 3> b;
    if (!(norm > 0.0) || !std::isfinite(norm)) {
        b << 1, 0, 0, 0, 1, 0;
        return b;
    }
    const Eigen::Vector3d n = v / norm;
    // b1 from the world axis least aligned with n (|n . axis| <= 1/sqrt(3)): never near-parallel.
    Eigen::Index least = 0;
    n.cwiseAbs().minCoeff(&least);
    const Eigen::Vector3d b1 = n.cross(Eigen::Vector3d::Unit(least)).normalized();
    b.row(0) = b1.transpose();
    b.row(1) = n.cross(b1).transpose();
    return b;
}

void OrientationVectorTask::compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                                         const Eigen::Ref<const Eigen::VectorXd>&) {
    robot::frame_jacobian(model, data, frame, frame_jacobian_);
    const Eigen::Vector3d v = data.oMf[static_cast<std::size_t>(frame)].R * axis;
    const Eigen::Vector3d s = target.cross(v);
    // de/dt = V_t x (w x V) = -[V_t]x [V]x w.
    const Eigen::Matrix3d m = robot::skew(target) * robot::skew(v);
    // The error and its Jacobian in world axes (3 rows); every case below keeps both orthogonal to
    // V_t, so the target_plane form is the same rows in a basis of that plane.
    Eigen::Vector3d e;
    Eigen::Matrix3d de_dw;
    const double c = target.dot(v);
    const double sn = s.norm();
    if (c >= 0.0) {
        e = s;
        de_dw = m;
    } else if (sn < 1e-9) {
        // Past 90 deg, |V_t x V| = sin(theta) falls again and vanishes at V = -V_t: a Gauss-Newton
        // step on it turns V away from the target, and the task settles, error zero, pointing the
        // opposite way (seen on the character validation's head, docs/validate-character.md). There
        // the error's size is g = 2 - sin(theta) along u = (V_t x V) / sin(theta), which rises to 2
        // at 180 deg and meets the sine at 90 deg with the same value and slope.
        // At V = -V_t every turn about an axis across V_t brings it nearer; pick one.
        Eigen::Vector3d u = target.cross(Eigen::Vector3d::UnitX());
        if (u.norm() < 0.5) u = target.cross(Eigen::Vector3d::UnitY());
        u.normalize();
        e = 2.0 * u;
        de_dw = -(Eigen::Matrix3d::Identity() - target * target.transpose());
    } else {
        // e = f s with f = g / sin(theta); de = f ds + s df, df = f'(theta) dtheta,
        // dtheta = s.w / sin(theta), f' = -2 cos / sin^2.
        const double f = (2.0 - sn) / sn;
        e = f * s;
        de_dw = f * m + (2.0 * c / (sn * sn * sn)) * s * s.transpose();
    }
    if (form == OrientationVectorRows::world) {
        full_error_ = e;
        full_jacobian_.noalias() = de_dw * frame_jacobian_.bottomRows(3);
        return;
    }
    const Eigen::Matrix<double, 2, 3> b = plane_basis(target);
    full_error_.noalias() = b * e;
    const Eigen::Matrix<double, 2, 3> bm = b * de_dw;
    full_jacobian_.noalias() = bm * frame_jacobian_.bottomRows(3);
}

ComGroundTask::ComGroundTask(const robot::RobotModel& model, const Eigen::Vector2d& target_xy)
    : Task(2, model.nv), target(target_xy),
      com_jacobian_(Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, model.nv)) {}

void ComGroundTask::compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                                 const Eigen::Ref<const Eigen::VectorXd>&) {
    if (!data.com_valid) throw std::logic_error("ComGroundTask: call center_of_mass first");
    robot::com_jacobian(model, data, com_jacobian_);
    full_error_ = target - data.com.head<2>();
    full_jacobian_ = com_jacobian_.topRows(2);
}

PostureTask::PostureTask(const robot::RobotModel& model, const Eigen::VectorXd& target_joints)
    : Task(model.num_joints(), model.nv), target(target_joints) {
    if (target.size() != model.num_joints())
        throw std::invalid_argument(model.source + ": posture target needs one entry per joint");
    full_jacobian_.rightCols(model.num_joints()).setIdentity();
}

void PostureTask::compute_full(const robot::RobotModel& model, const robot::RobotData&,
                               const Eigen::Ref<const Eigen::VectorXd>& q) {
    full_error_ = target - q.tail(model.num_joints());
}

}  // namespace mimic::ik
