// Root-mean-square tracking errors between the stack's targets and the robot (thesis table 4.1;
// REFERENCE section 11): positions with x/y/z parts, orientation vectors as the angle between
// target and robot vector with pitch/yaw parts (an HN orientation vector has no roll: the thesis
// drops it, REFERENCE section 2), and the norm of the normal-vector difference (table 3.3).
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mimic::eval {

class RmsAccumulator {
public:
    void add(double e) {
        sum_ += e * e;
        ++n_;
    }
    double rms() const { return n_ > 0 ? std::sqrt(sum_ / double(n_)) : 0.0; }
    int count() const { return n_; }

private:
    double sum_ = 0.0;
    int n_ = 0;
};

// Position error target - robot: the norm and each axis.
struct PositionRms {
    RmsAccumulator norm, x, y, z;
    void add(const Eigen::Vector3d& error);
};

// Yaw atan2(v_y, v_x) and pitch atan2(-v_z, |v_xy|) of a direction, rad (x forward, z up: a
// positive pitch looks down, as a positive rotation about y).
double direction_yaw(const Eigen::Vector3d& v);
double direction_pitch(const Eigen::Vector3d& v);

// Orientation vector error, split so that the parts add up: the rotation theta u that turns the
// robot's vector v onto the target (u perpendicular to v) has a yaw part theta (u . a) about
// a = the vertical made perpendicular to v, and a pitch part theta (u . (a x v)) about the
// horizontal axis across v (positive: the target looks lower). a and a x v span the plane
// perpendicular to v, so yaw^2 + pitch^2 = theta^2 on every frame and the RMS add the same way:
// total^2 = yaw^2 + pitch^2, no part above the total (docs/retarget.md). The difference of yaw
// and pitch *angles* (the old parts) did not add: near vertical a small turn is a large yaw
// (head 36.05 deg total against a yaw part of 36.37 deg on a squat).
// heading: only the horizontal directions are compared (a target projected on the floor, the
// stack's "heading" task): angle = yaw = the heading difference, pitch 0.
struct DirectionParts {
    double angle = 0.0, yaw = 0.0, pitch = 0.0;  // rad
};
DirectionParts direction_parts(const Eigen::Vector3d& target, const Eigen::Vector3d& robot, bool heading = false);

// Angle (deg), its yaw and pitch parts (deg) and the norm of the vector difference (table 3.3's
// measure; for a heading, of the unit horizontal vectors).
struct DirectionRms {
    RmsAccumulator angle_deg, pitch_deg, yaw_deg, difference;
    void add(const Eigen::Vector3d& target, const Eigen::Vector3d& robot, bool heading = false);
};

// Rotation error of a 6D task: the angle of R_target R^T (deg).
double rotation_angle_deg(const Eigen::Matrix3d& target, const Eigen::Matrix3d& robot);

}  // namespace mimic::eval
