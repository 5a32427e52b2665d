// The thesis's orientation vector tasks (chest, waist, head: a unit vector V fixed in a link that
// should point along V_target) with the error as the rotation that takes V onto V_target, angle
// and axis, instead of the cross product V_target x V of REFERENCE section 3 (ik::OrientationVectorTask).
//
// Why: |V_target x V| = sin(angle). Past 90 degrees it shrinks as the angle grows, so a
// Gauss-Newton step on it turns V further away, to the antipode, where the error is zero again:
// a trunk that a higher level (the wrists) pulls beyond 90 degrees is then driven half a turn round
// by its own task (G1 on cmu_02_05: chest 167 deg RMS, waist yaw at its 150 degree limit), and
// the 90 degree crossing itself is a singularity ([V_t]x [V]x has rank 1 there). With the angle
// as error the step always turns V towards V_target, and the level's error is the angle in rad.
// Near 0 both forms agree to first order (e = V x V_t ~ V_t x V with the opposite Jacobian sign).
#pragma once

#include <Eigen/Core>

#include "src/ik/tasks.hpp"

namespace mimic::retarget {

// V = R_frame axis; e = theta u, u = (V x V_t) / |V x V_t|, theta = angle(V, V_t) in [0, pi]
// (at theta = pi, u is the axis perpendicular to V nearest to world z: turn about the vertical);
// J = (I - V V^T) J_ang: turning the link by w moves V by w x V, the component of w along V does
// nothing, and a step w = e puts V on V_t exactly (3 rows, rank 2, as the cross-product form).
class DirectionTask : public ik::Task {
public:
    DirectionTask(const robot::RobotModel& model, int frame, const Eigen::Vector3d& axis, const Eigen::Vector3d& target);
    int frame;
    Eigen::Vector3d axis;    // unit vector in the frame
    Eigen::Vector3d target;  // unit vector in the world

protected:
    void compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& q) override;
};

// A heading: only the horizontal direction of V is a target, e = wrap(psi_t - psi) with psi =
// atan2(V_y, V_x) (1 row), J = dpsi/dv = [-V_z V_x, -V_z V_y, V_x^2 + V_y^2] / (V_x^2 + V_y^2) J_ang
// (dV = w x V). For the waist: the HN waist_forward is projected on the floor (hn_elements.json,
// "ground"), so its pitch is always 0 and says nothing about the performer's pelvis. Compared as a
// full vector (DirectionTask) it asked the robot for a level pelvis as well: one row more than
// the trunk has. HRP-2 has 10 DoF from the feet to the head (the waist's 6 through the legs, chest
// 2, neck 2) for CoM 2 + head position 3 + chest 2 + waist 2 + head 2 = 11 rows, so the lowest
// level, the head's direction, lost a whole row: 2.3 deg RMS on a standing performer who only
// turns the head +-30 deg, 4.7 deg when he nods +-20 deg (0.00 with the heading; tests/
// retarget_head_turn_test.cpp). A V within 0.1 deg of vertical has no heading: the row is zero.
class HeadingTask : public ik::Task {
public:
    HeadingTask(const robot::RobotModel& model, int frame, const Eigen::Vector3d& axis, const Eigen::Vector3d& target);
    int frame;
    Eigen::Vector3d axis;    // unit vector in the frame
    Eigen::Vector3d target;  // in the world; only its horizontal direction counts

protected:
    void compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& q) override;
};

// Signed heading difference psi(t) - psi(v) wrapped to [-pi, pi] (rad); 0 when either is vertical.
double heading_error(const Eigen::Vector3d& v, const Eigen::Vector3d& t);

// The error of DirectionTask alone (rad, the rotation vector taking v onto t; both unit vectors).
Eigen::Vector3d direction_error(const Eigen::Vector3d& v, const Eigen::Vector3d& t);

}  // namespace mimic::retarget
