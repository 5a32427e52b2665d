// Joint limit violations of a solved motion (REFERENCE section 11): per joint and frame, a position
// outside [lower, upper] or a velocity (backward difference) beyond the URDF velocity limit, with a
// tolerance for rounding (1e-9 rad, and 1e-6 relative on speed) so only real excesses count.
#pragma once

#include <Eigen/Core>

namespace mimic::eval {

struct LimitViolations {
    int joint_position = 0;        // joint-frames outside the range
    int joint_velocity = 0;        // joint-frames faster than the limit
    double worst_position_excess = 0.0;  // rad (or m)
    double worst_velocity_ratio = 0.0;   // largest |qdot| / v_max over all joint-frames
    // Frames where some joint moves at 99.9% of its limit or more: the motion asks for more speed
    // than the robot has there (the solver's velocity box holds it on the limit).
    int frames_at_velocity_limit = 0;
};

// joints: joints x frames. v_max <= 0 or infinite bounds are not checked.
LimitViolations count_limit_violations(const Eigen::MatrixXd& joints, const Eigen::VectorXd& q_min,
                                       const Eigen::VectorXd& q_max, const Eigen::VectorXd& v_max, double dt);

}  // namespace mimic::eval
