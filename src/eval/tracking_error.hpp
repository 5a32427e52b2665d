// Root-mean-square tracking errors between the stack's targets and the robot (thesis table 4.1;
// REFERENCE section 11): positions with x/y/z parts, orientation vectors as the angle between
// target and robot vector with pitch/yaw parts (an HN orientation vector has no roll: the thesis
// drops it, REFERENCE section 2), and the norm of the normal-vector difference (table 3.3).
#pragma once

#include <cmath>

#include <Eigen/Core>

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

// Orientation vector error: angle (deg), pitch and yaw differences (deg, yaw wrapped to
// [-180, 180]) and the norm of the vector difference (table 3.3's measure).
struct DirectionRms {
    RmsAccumulator angle_deg, pitch_deg, yaw_deg, difference;
    void add(const Eigen::Vector3d& target, const Eigen::Vector3d& robot);
};

// Rotation error of a 6D task: the angle of R_target R^T (deg).
double rotation_angle_deg(const Eigen::Matrix3d& target, const Eigen::Matrix3d& robot);

}  // namespace mimic::eval
