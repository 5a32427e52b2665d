// Tasks on a point rigidly attached to a link at an offset (the robot map's `offset`, e.g. G1's
// head point 0.45 m above head_link): the same errors as ik::PositionTask and ik::PoseTask, with
// the Jacobian taken at the point instead of the frame origin.
#pragma once

#include <Eigen/Core>

#include "src/ik/tasks.hpp"

namespace mimic::retarget {

// p = oMf.act(offset); e = p_target - p; J = linear rows of the point Jacobian.
class PointPositionTask : public ik::Task {
public:
    PointPositionTask(const robot::RobotModel& model, int frame, const Eigen::Vector3d& offset);
    int frame;
    Eigen::Vector3d offset;
    Eigen::Vector3d target = Eigen::Vector3d::Zero();

protected:
    void compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& q) override;
};

// Pose of the frame translated by `offset` (rotation of the frame): e = [p_t - p; log(R_t R^T)],
// J = [J_lin(point); Jr^-1(e_rot) J_ang] as in ik::PoseTask.
class PointPoseTask : public ik::Task {
public:
    PointPoseTask(const robot::RobotModel& model, int frame, const Eigen::Vector3d& offset);
    int frame;
    Eigen::Vector3d offset;
    robot::SE3 target;

protected:
    void compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& q) override;
};

}  // namespace mimic::retarget
