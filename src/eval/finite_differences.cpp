#include "src/eval/finite_differences.hpp"

#include "src/ik/tasks.hpp"
#include "src/robot/configuration.hpp"

namespace mimic::eval {

void configuration_difference(const robot::RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& a,
                              const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> out) {
    const robot::SE3 pa = robot::base_placement(a);
    const robot::SE3 pb = robot::base_placement(b);
    out.head<3>() = pb.p - pa.p;
    out.segment<3>(3) = ik::log_so3(pb.R * pa.R.transpose());
    out.tail(model.num_joints()) = b.tail(model.num_joints()) - a.tail(model.num_joints());
}

void differentiate_motion(const robot::RobotModel& model, const Eigen::MatrixXd& motion, double dt,
                          Eigen::MatrixXd& v, Eigen::MatrixXd& a) {
    const Eigen::Index n = motion.cols();
    v = Eigen::MatrixXd::Zero(model.nv, n);
    a = Eigen::MatrixXd::Zero(model.nv, n);
    if (n < 2 || dt <= 0) return;
    // forward[i] = q_{i+1} (-) q_i, i in [0, n-1)
    Eigen::MatrixXd forward(model.nv, n - 1);
    for (Eigen::Index i = 0; i + 1 < n; ++i) configuration_difference(model, motion.col(i), motion.col(i + 1), forward.col(i));
    v.col(0) = forward.col(0) / dt;
    v.col(n - 1) = forward.col(n - 2) / dt;
    for (Eigen::Index i = 1; i + 1 < n; ++i) {
        Eigen::VectorXd across(model.nv);
        configuration_difference(model, motion.col(i - 1), motion.col(i + 1), across);
        v.col(i) = across / (2 * dt);
        a.col(i) = (forward.col(i) - forward.col(i - 1)) / (dt * dt);
    }
    if (n >= 3) {
        a.col(0) = a.col(1);
        a.col(n - 1) = a.col(n - 2);
    }
}

}  // namespace mimic::eval
