// RobotData: every buffer the kinematics and dynamics algorithms write, sized once from a
// RobotModel so that the per-frame path allocates nothing. One per thread; the model is shared.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "src/robot/robot_model.hpp"
#include "src/robot/spatial.hpp"

namespace mimic::robot {

struct RobotData {
    explicit RobotData(const RobotModel& model);

    // forward_kinematics
    std::vector<SE3> liMi;  // per body: parent body frame -> body frame at q
    std::vector<SE3> oMi;   // per body: world <- body
    std::vector<SE3> oMf;   // per frame: world <- frame

    // compute_joint_jacobians: column k is the motion of dof k as a 6D vector [linear; angular]
    // in world axes at the world origin (so a point P moves with linear + angular x P).
    Matrix6Xd J;
    bool jacobians_valid = false;  // set by compute_joint_jacobians, cleared by forward_kinematics

    // center_of_mass
    Eigen::Vector3d com = Eigen::Vector3d::Zero();       // whole-body CoM, world
    std::vector<Eigen::Vector3d> subtree_com;            // per body, world
    bool com_valid = false;

    // rnea / momentum: per body, in the body frame
    std::vector<Vector6d> v;  // spatial velocity
    std::vector<Vector6d> a;  // spatial acceleration (gravity folded in as a base acceleration)
    std::vector<Vector6d> f;  // net spatial force transmitted through the body's joint
    Eigen::VectorXd tau;      // rnea result, size nv

    // momentum: whole-body linear momentum and angular momentum about the CoM, world axes
    Eigen::Vector3d linear_momentum = Eigen::Vector3d::Zero();
    Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();
};

}  // namespace mimic::robot
