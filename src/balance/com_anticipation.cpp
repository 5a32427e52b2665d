#include "src/balance/com_anticipation.hpp"

namespace mimic::balance {

ComAnticipation::ComAnticipation(const ComAnticipationOptions& options, const Eigen::Vector2d& com_start,
                                 const Eigen::Vector2d& left_sole, const Eigen::Vector2d& right_sole)
    : options_(options), com_(com_start), left_(left_sole), right_(right_sole) {
    const Eigen::Vector2d d = right_ - left_;
    feet_axis_ = d.norm() > 1e-9 ? Eigen::Vector2d(d / d.norm()) : Eigen::Vector2d(0.0, -1.0);
}

const Eigen::Vector2d& ComAnticipation::step(Stance stance, const Eigen::Vector2d& head_velocity, double dt) {
    Eigen::Vector2d next;
    if (stance == Stance::double_support) {
        // Eq. 4.15, DS: the head's sideways displacement over the frame, projected on the feet axis.
        next = com_ + options_.alpha * (head_velocity.dot(feet_axis_) * dt) * feet_axis_;
    } else {
        // Eq. 4.15, SS: over the support foot, led a little by the head.
        const Eigen::Vector2d& foot = stance == Stance::left_support ? left_ : right_;
        next = foot + options_.beta * head_velocity;
    }
    if (!next.allFinite()) return com_;  // never a NaN: keep the previous target
    const Eigen::Vector2d move = next - com_;
    const double max_move = options_.max_speed_mps * dt;
    if (options_.max_speed_mps > 0 && move.norm() > max_move) next = com_ + move * (max_move / move.norm());
    com_ = next;
    return com_;
}

}  // namespace mimic::balance
