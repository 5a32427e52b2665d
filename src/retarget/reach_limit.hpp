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
// f is continuous with slope 1 at r - b, increasing, and below r for every d (it never asks for a
// fully stretched, singular arm). Targets nearer than r - b are untouched.
#pragma once

#include <Eigen/Core>

namespace mimic::retarget {

// The distance the wrist is aimed at for a target `distance` from the shoulder (f above).
double reach_limited_distance(double distance, double reach, double blend);

// The point aimed at: shoulder + f(d) (target - shoulder) / d; the target itself when the reach is
// not positive (no arm found) or the target sits on the shoulder.
Eigen::Vector3d reach_limited_target(const Eigen::Vector3d& target, const Eigen::Vector3d& shoulder, double reach,
                                     double blend);

}  // namespace mimic::retarget
