#include "src/retarget/point_tasks.hpp"

#include "src/robot/frame_jacobian.hpp"

namespace mimic::retarget {

PointPositionTask::PointPositionTask(const robot::RobotModel& model, int frame_index, const Eigen::Vector3d& point_offset)
    : Task(3, model.nv), frame(frame_index), offset(point_offset) {}

void PointPositionTask::compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                                     const Eigen::Ref<const Eigen::VectorXd>&) {
    const Eigen::Vector3d p = data.oMf[std::size_t(frame)].act(offset);
    robot::body_point_jacobian(model, data, model.frames[std::size_t(frame)].body, p, frame_jacobian_);
    full_error_ = target - p;
    full_jacobian_ = frame_jacobian_.topRows(3);
}

PointPoseTask::PointPoseTask(const robot::RobotModel& model, int frame_index, const Eigen::Vector3d& point_offset)
    : Task(6, model.nv), frame(frame_index), offset(point_offset) {}

void PointPoseTask::compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                                 const Eigen::Ref<const Eigen::VectorXd>&) {
    const robot::SE3& pose = data.oMf[std::size_t(frame)];
    const Eigen::Vector3d p = pose.act(offset);
    robot::body_point_jacobian(model, data, model.frames[std::size_t(frame)].body, p, frame_jacobian_);
    const Eigen::Vector3d phi = ik::log_so3(target.R * pose.R.transpose());
    full_error_.head<3>() = target.p - p;
    full_error_.tail<3>() = phi;
    full_jacobian_.topRows(3) = frame_jacobian_.topRows(3);
    full_jacobian_.bottomRows(3).noalias() = ik::inverse_right_jacobian_so3(phi) * frame_jacobian_.bottomRows(3);
}

}  // namespace mimic::retarget
