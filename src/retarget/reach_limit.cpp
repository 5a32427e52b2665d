#include "src/retarget/reach_limit.hpp"

#include <algorithm>
#include <cmath>



namespace mimic::retarget {

double reach_limited_distance(double distance, double reach, double blend) {
    const double b = std::clamp(blend, 1e-9, reach);
    const double start = reach - b;
    if (!(distance > start)) return distance;  // also NaN: left to the caller's finite checks
    return reach - b * std::exp(-(distance - start) / b);
}

Eigen::Vector3d reach_limited_target(const Eigen::Vector3d& target, const Eigen::Vector3d& shoulder, double reach,
                                     double blend) {
    const Eigen::Vector3d d = target - shoulder;
    const double distance = d.norm();
    if (!(reach > 0.0) || !(distance > 1e-12) || !std::isfinite(distance)) return target;
    const double aimed = reach_limited_distance(distance, reach, blend);
    if (aimed == distance) return target;
    return shoulder + (aimed / distance) * d;
}

ReachLimitedPoseTask::ReachLimitedPoseTask(const robot::RobotModel& model, int frame_index,
                                           const Eigen::Vector3d& point_offset, int shoulder, double arm_reach,
                                           double blend_width)
    : PointPoseTask(model, frame_index, point_offset),
      shoulder_body(shoulder),
      reach(arm_reach),
      blend(blend_width) {}

void ReachLimitedPoseTask::compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                                        const Eigen::Ref<const Eigen::VectorXd>& q) {
    const Eigen::Vector3d s = data.oMi[std::size_t(shoulder_body)].p;
    target = goal;
    target.p = reach_limited_target(goal.p, s, reach, blend);
    limited = target.p != goal.p;
    PointPoseTask::compute_full(model, data, q);
}

}  // namespace mimic::retarget
