// Reach-limited wrist targets (docs/retarget.md, "Reach-limited wrists"). A wrist target the arm
// cannot reach is still a least-squares task for the solver: the wrist level then uses every joint
// above the shoulder (trunk, base) to shorten the distance, and the levels below it (chest, waist,
// head) pay for centimetres the arm never closes. Animation retargeting's usual answer is to aim
// an out-of-reach end effector at the nearest point the limb can reach instead; the thesis does
// not (its targets are the scaled HN as they are). This is the project's choice, measured in
// docs/retarget.md and docs/validate-character.md.
//
// Here the target is pulled onto the sphere of the arm's reach about the shoulder joint with a
// smooth saturation (ours: an exponential approach), so that the aimed point is C1 in the target:
// no kink as the hand passes the reach, which would be a velocity step in the motion.
//   d = |p_target - p_shoulder|, r = reach, b = blend width
//   aimed distance f(d) = d                            for d <= r - b
//                  f(d) = r - b exp(-(d - r + b) / b)  beyond
// f is continuous with slope 1 at r - b, increasing, and below r for every d (the arm is asked to
// be fully stretched only in the limit). Targets nearer than r - b are untouched.
//
// The aimed point a = s + f(d) u (u the unit vector shoulder -> target) moves with the shoulder s,
// and the task's Jacobian does not say so (J = J_p: a is taken as fixed at each iteration). So
// where the limb cannot stretch to a (a joint range in the way), the trunk closes the gap, a moves
// on with the shoulder, and the trunk keeps leaning: HRP-2's arm towards a target 0.5 m in front
// of the hand ends 6.1 cm short, not the arm alone's 16 cm (tests/retarget_reach_limit_test.cpp). s is therefore the shoulder (glenohumeral) joint
// and r the upper arm + forearm (ArmReach::reach_m), which the limb below s reaches stretched; the
// whole chain's length from the clavicle, which the clavicle's range need not let line up, left
// the proportioned Boxing_Toes' chest 0.064 on the whole take (0.020 from the glenohumeral joint).
// Tried and measured, on that copy's first 800 frames (ranges + 90 deg, the sphere then about the
// clavicle): J = J_p - A J_s with
// A = da/ds = (1 - f') u u^T + (1 - f/d) (I - u u^T), the exact Jacobian of a (the trunk then
// gains nothing by moving the shoulder towards the target): head 0.286 instead of 0.051, since
// deep beyond the reach the wrist's radial row vanishes for every joint and the damped step on
// that near-singular row kicks the levels below; with f saturating at r - b instead (the arm
// never straight) the original's head 0.33, the copy's 0.67. Neither adopted.
#pragma once

#include <Eigen/Core>

#include "src/retarget/point_tasks.hpp"

namespace mimic::retarget {

// The distance the wrist is aimed at for a target `distance` from the shoulder (f above).
double reach_limited_distance(double distance, double reach, double blend);

// The point aimed at: shoulder + f(d) (target - shoulder) / d; the target itself when the reach is
// not positive (no arm found) or the target sits on the shoulder.
Eigen::Vector3d reach_limited_target(const Eigen::Vector3d& target, const Eigen::Vector3d& shoulder, double reach,
                                     double blend);

// The wrist's 6D task (PointPoseTask's error and Jacobian) aimed at `goal` pulled into the reach
// of the arm about `shoulder_body`'s joint origin, recomputed at every compute (above).
// The rotation target is the goal's. No allocation after construction.
class ReachLimitedPoseTask : public PointPoseTask {
public:
    ReachLimitedPoseTask(const robot::RobotModel& model, int frame, const Eigen::Vector3d& offset, int shoulder_body,
                         double reach, double blend);
    robot::SE3 goal;        // the unlimited target
    int shoulder_body;
    double reach, blend;
    bool limited = false;   // the last compute moved the target (the goal beyond reach - blend)

protected:
    void compute_full(const robot::RobotModel& model, const robot::RobotData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& q) override;
};

}  // namespace mimic::retarget
