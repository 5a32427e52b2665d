#include "src/robot/robot_data.hpp"

namespace mimic::robot {

RobotData::RobotData(const RobotModel& model)
    : liMi(model.bodies.size()),
      oMi(model.bodies.size()),
      oMf(model.frames.size()),
      J(Matrix6Xd::Zero(6, model.nv)),
      subtree_com(model.bodies.size(), Eigen::Vector3d::Zero()),
      v(model.bodies.size(), Vector6d::Zero()),
      a(model.bodies.size(), Vector6d::Zero()),
      f(model.bodies.size(), Vector6d::Zero()),
      tau(Eigen::VectorXd::Zero(model.nv)) {}

}  // namespace mimic::robot
