// The CoM anticipation model (thesis eq. 4.15; REFERENCE section 4): the target of the CoM ground
// projection when the feet stay down,
//   double support:  CoM_i = CoM_{i-1} + alpha (V_head . V_feet) V_feet
//   single support:  CoM_i = p_foot + beta V_head
// V_feet the unit vector from the robot's left foot to its right foot, p_foot the support foot's
// sole centre (x, y), V_head the HN head's horizontal velocity.
//
// Units, which the thesis leaves open: in double support V_head enters as the head's displacement
// over the frame (velocity x dt), so alpha is the dimensionless share of the head's sideways
// motion that the CoM follows, the same at every capture rate; in single support V_head is in m/s
// and beta (s) a small lead towards where the head goes. Thesis values alpha = 0.12, beta = 0.01.
// A stance change moves the target from the feet centre line onto a foot at once; our addition,
// not the thesis's, is a speed limit on the target (max_speed_mps) so the CoM task gets a path it
// can follow instead of a step.
#pragma once

#include <Eigen/Core>

#include "src/balance/stance_detection.hpp"

namespace mimic::balance {

struct ComAnticipationOptions {
    double alpha = 0.12;
    double beta = 0.01;         // s
    double max_speed_mps = 0.3; // limit on the target's speed; <= 0: none
};

class ComAnticipation {
public:
    // com_start: the robot's CoM ground projection at its starting posture; left/right_sole: the
    // fixed soles' centres (x, y).
    ComAnticipation(const ComAnticipationOptions& options, const Eigen::Vector2d& com_start,
                    const Eigen::Vector2d& left_sole, const Eigen::Vector2d& right_sole);
    // The target at this frame. head_velocity: HN head velocity (x, y), m/s; dt: frame period.
    const Eigen::Vector2d& step(Stance stance, const Eigen::Vector2d& head_velocity, double dt);
    const Eigen::Vector2d& target() const { return com_; }

private:
    ComAnticipationOptions options_;
    Eigen::Vector2d com_;
    Eigen::Vector2d left_, right_, feet_axis_;
};

}  // namespace mimic::balance
