// Everything a kinematics or dynamics user of src/robot needs, in one include. One algorithm per
// header (Pinocchio style); the usual per-frame sequence for a whole-body IK is
//   forward_kinematics(model, data, q);      // body and frame placements (world)
//   compute_joint_jacobians(model, data);    // per-dof motion columns (world)
//   frame_jacobian(model, data, frame, J);   // 6 x nv at each task frame, world-aligned
//   center_of_mass(model, data);             // data.com (world)
//   com_jacobian(model, data, Jcom);         // 3 x nv
// and rnea(model, data, q, v, a) for the generalized forces (base wrench first) of a motion.
// Conventions (q, v layout, quaternion w x y z, world-aligned base velocity): robot_model.hpp.
#pragma once

#include "src/robot/center_of_mass.hpp"
#include "src/robot/configuration.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/frame_jacobian.hpp"
#include "src/robot/rnea.hpp"
#include "src/robot/robot_data.hpp"
#include "src/robot/robot_model.hpp"
