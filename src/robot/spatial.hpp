// Spatial algebra on fixed-size Eigen types: rigid transforms (SE3), 6D motion and force vectors
// and their cross products, used by the kinematics and RNEA loops.
//
// Conventions (stated once, used everywhere in src/robot/):
//  - A 6D motion vector is [linear; angular] = [v; w]: v is the velocity of the point at the frame
//    origin, w the angular velocity, both expressed in that frame (Pinocchio's order).
//  - A 6D force vector is [force; moment about the frame origin] = [f; n].
//  - SE3 aMb maps coordinates in frame b to frame a: x_a = R x_b + p.
// Formulas: Featherstone, Rigid Body Dynamics Algorithms (2008), ch. 2 (eq. 2.31-2.33 cross
// products, table 2.2 transforms), written for the linear-first order.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mimic::robot {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// [a]x: the matrix with skew(a) * b == a.cross(b).
inline Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
    Eigen::Matrix3d s;
    s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
    return s;
}

// A rigid transform aMb (rotation R, translation p).
struct SE3 {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();

    static SE3 identity() { return SE3{}; }
    // aMb * bMc = aMc
    SE3 operator*(const SE3& m) const { return SE3{R * m.R, R * m.p + p}; }
    SE3 inverse() const { return SE3{R.transpose(), -(R.transpose() * p)}; }
    Eigen::Vector3d act(const Eigen::Vector3d& x) const { return R * x + p; }
};

// With m = parentMchild, maps a motion vector expressed in the parent frame (at its origin) to the
// child frame (at the child origin): Featherstone's X from parent to child.
inline Vector6d motion_to_child(const SE3& m, const Vector6d& v_parent) {
    const Eigen::Vector3d w = v_parent.tail<3>();
    Vector6d out;
    out.head<3>() = m.R.transpose() * (v_parent.head<3>() + w.cross(m.p));
    out.tail<3>() = m.R.transpose() * w;
    return out;
}

// With m = parentMchild, maps a force vector expressed in the child frame to the parent frame
// (the dual of motion_to_child: X^* = X^-T).
inline Vector6d force_to_parent(const SE3& m, const Vector6d& f_child) {
    Vector6d out;
    out.head<3>() = m.R * f_child.head<3>();
    out.tail<3>() = m.R * f_child.tail<3>() + m.p.cross(out.head<3>());
    return out;
}

// v x m (motion cross motion), Featherstone eq. 2.31 in [linear; angular] order.
inline Vector6d cross_motion(const Vector6d& v, const Vector6d& m) {
    const Eigen::Vector3d w = v.tail<3>();
    Vector6d out;
    out.head<3>() = w.cross(m.head<3>()) + v.head<3>().cross(m.tail<3>());
    out.tail<3>() = w.cross(m.tail<3>());
    return out;
}

// v x* f (motion cross force), Featherstone eq. 2.32 in [linear; angular] order.
inline Vector6d cross_force(const Vector6d& v, const Vector6d& f) {
    const Eigen::Vector3d w = v.tail<3>();
    Vector6d out;
    out.head<3>() = w.cross(f.head<3>());
    out.tail<3>() = w.cross(f.tail<3>()) + v.head<3>().cross(f.head<3>());
    return out;
}

// Spatial inertia of a rigid body in its own frame: mass, centre of mass c and rotational inertia
// about the centre of mass, both in the body frame.
struct SpatialInertia {
    double mass = 0.0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();

    // I * v: the momentum [linear; angular about the frame origin] of the body moving with v.
    // Linear momentum m (v + w x c); angular about the origin I_c w + c x (linear momentum).
    Vector6d operator*(const Vector6d& v) const {
        const Eigen::Vector3d w = v.tail<3>();
        Vector6d h;
        h.head<3>() = mass * (v.head<3>() + w.cross(com));
        h.tail<3>() = inertia_com * w + com.cross(h.head<3>());
        return h;
    }
};

}  // namespace mimic::robot
