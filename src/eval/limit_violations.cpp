#include "src/eval/limit_violations.hpp"

#include <algorithm>
#include <cmath>

namespace mimic::eval {

LimitViolations count_limit_violations(const Eigen::MatrixXd& joints, const Eigen::VectorXd& q_min,
                                       const Eigen::VectorXd& q_max, const Eigen::VectorXd& v_max, double dt) {
    constexpr double kPositionTolerance = 1e-9;
    constexpr double kSpeedTolerance = 1e-6;
    constexpr double kAtLimit = 0.999;
    LimitViolations out;
    for (Eigen::Index i = 0; i < joints.cols(); ++i) {
        bool at_limit = false;
        for (Eigen::Index j = 0; j < joints.rows(); ++j) {
            const double q = joints(j, i);
            const double excess = std::max(q_min[j] - q, q - q_max[j]);
            if (excess > kPositionTolerance) ++out.joint_position;
            out.worst_position_excess = std::max(out.worst_position_excess, excess);
            if (i == 0 || dt <= 0 || !(v_max[j] > 0)) continue;
            const double ratio = std::abs(q - joints(j, i - 1)) / dt / v_max[j];
            if (ratio > 1.0 + kSpeedTolerance) ++out.joint_velocity;
            out.worst_velocity_ratio = std::max(out.worst_velocity_ratio, ratio);
            at_limit = at_limit || ratio >= kAtLimit;
        }
        if (at_limit) ++out.frames_at_velocity_limit;
    }
    return out;
}

}  // namespace mimic::eval
