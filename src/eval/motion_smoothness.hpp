// How smoothly a solved motion moves, measured against the targets it follows (issue 15 item 2:
// "no joint reverses its direction on consecutive frames more than the targets do"; the figures
// are discussed in docs/retarget.md, "Joint accelerations and chatter").
//
// A stream (a joint angle, or one coordinate of a tracked point) *reverses* at frame i when its
// velocity changes sign between the step before (x_i - x_{i-1}) and the step after
// (x_{i+1} - x_i), both steps faster than a speed floor. The floor keeps the smooth turning
// points of a real motion out: at a turn the velocity passes through zero, so the steps on either
// side are slow, while a joint that chatters reverses at speed. Joints use 5% of their velocity
// limit (0.25 rad/s for a 5 rad/s joint), points 0.05 m/s.
//
// The task-space count is the fair comparison: the same rule on the targets (CoM x, y; head and
// wrist positions x, y, z) and on what the robot achieved. A robot that follows its targets
// reverses as often as they do. Low-passed captured targets (the 6 Hz default) do not reverse at
// speed at all at 100 Hz or more, so there every reversal of the robot's points is the solver's.
//
// A chatter frame: the whole joint motion turns back, cos(dq_before, dq_after) < -0.3 with both
// steps faster than 0.5 rad/s (joint-space norm): the period-2 alternation that no captured
// motion has at 100 Hz or more.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace mimic::eval {

struct JointSmoothness {
    int joint = -1;                  // row of the joint matrix
    std::string name;                // filled by the caller that knows the model
    int reversals = 0;
    double acceleration_p95 = 0.0;   // |second difference| / dt^2, rad/s^2 (m/s^2)
    double acceleration_max = 0.0;
};

struct MotionSmoothness {
    double duration_s = 0.0;
    double joint_reversals_per_s = 0.0;     // per joint, mean over the joints
    int chatter_frames = 0;
    double acceleration_p95 = 0.0;          // over every joint and frame
    std::vector<JointSmoothness> joints;    // one per joint, the most reversals first
    // Task space: reversals per second summed over the streams, of the targets and of the robot.
    double target_reversals_per_s = 0.0;
    double achieved_reversals_per_s = 0.0;
};

// Reversals of one sampled stream (see above) with the given speed floor (units per second).
int count_reversals(const Eigen::Ref<const Eigen::RowVectorXd>& x, double dt, double min_speed);

// joints: joints x frames; v_max: per joint (<= 0 or infinite: a floor of 0.2 rad/s).
// target_points, achieved_points: streams x frames, in metres (may be empty, 0 rows).
MotionSmoothness measure_smoothness(const Eigen::MatrixXd& joints, const Eigen::VectorXd& v_max, double dt,
                                    const Eigen::MatrixXd& target_points, const Eigen::MatrixXd& achieved_points);

// One line for the command's summary and report.md, e.g. "joints reverse at speed 5.4 times a
// second each (most: LARM_JOINT3 9.5); tracked points 8.0 reversals/s, their targets 0.0; chatter
// on 278 frames; joint accelerations 193 rad/s^2 at the 95th percentile".
std::string describe_smoothness(const MotionSmoothness& s);

}  // namespace mimic::eval
