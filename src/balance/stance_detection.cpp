#include "src/balance/stance_detection.hpp"

namespace mimic::balance {

const char* stance_name(Stance s) {
    switch (s) {
        case Stance::double_support: return "double_support";
        case Stance::left_support: return "left_support";
        case Stance::right_support: return "right_support";
    }
    return "?";
}

void StanceDetector::update_foot(Foot& foot, const Eigen::Vector3d& p, double dt) const {
    if (!foot.seen) {
        foot.seen = true, foot.last = p, foot.ground_z = p.z();
        return;
    }
    const double height = p.z() - foot.ground_z;
    const double speed = dt > 0 ? (p - foot.last).head<2>().norm() / dt : 0.0;
    foot.last = p;
    if (!foot.lifted) {
        foot.lifted = height > options_.lift_height_m || speed > options_.lift_speed_mps;
    } else {
        foot.lifted = !(height < options_.land_height_m && speed < options_.land_speed_mps);
    }
}

Stance StanceDetector::step(const hn::HnFrame& frame, double dt) {
    if (frame.is_valid(hn::HnElement::left_foot)) update_foot(left_, frame[hn::HnElement::left_foot], dt);
    if (frame.is_valid(hn::HnElement::right_foot)) update_foot(right_, frame[hn::HnElement::right_foot], dt);
    if (!left_.lifted && !right_.lifted) stance_ = Stance::double_support;
    else if (left_.lifted && !right_.lifted) stance_ = Stance::right_support;
    else if (right_.lifted && !left_.lifted) stance_ = Stance::left_support;
    return stance_;  // both lifted: unchanged
}

}  // namespace mimic::balance
