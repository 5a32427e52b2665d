#include "src/balance/balance_plan.hpp"

#include "src/balance/support_polygon.hpp"

namespace mimic::balance {

std::array<Eigen::Vector2d, 8> sole_corners(const robot::SE3& left_foot, const SoleShape& left_sole,
                                            const robot::SE3& right_foot, const SoleShape& right_sole) {
    std::array<Eigen::Vector2d, 8> out;
    for (std::size_t k = 0; k < 4; ++k) {
        out[k] = left_foot.act(left_sole.corners[k]).head<2>();
        out[4 + k] = right_foot.act(right_sole.corners[k]).head<2>();
    }
    return out;
}

BalancePlan plan_feet_fixed(const std::vector<hn::HnFrame>& hn, double dt, const RobotFeetStart& start,
                            const FeetFixedOptions& options) {
    BalancePlan plan;
    plan.mode = "feet-fixed";
    plan.com_height_m = start.com_height_m;
    plan.footprints = 2;
    const std::array<Eigen::Vector2d, 8> corners =
        sole_corners(start.left_foot, start.left_sole, start.right_foot, start.right_sole);
    Eigen::Vector2d left_centre = Eigen::Vector2d::Zero(), right_centre = Eigen::Vector2d::Zero();
    for (std::size_t k = 0; k < 4; ++k) left_centre += corners[k] / 4.0, right_centre += corners[4 + k] / 4.0;
    const std::vector<Eigen::Vector2d> support = convex_hull(std::vector<Eigen::Vector2d>(corners.begin(), corners.end()));

    StanceDetector stance(options.stance);
    ComAnticipation com(options.com, start.com, left_centre, right_centre);
    Eigen::Vector3d last_head = Eigen::Vector3d::Zero();
    bool has_last_head = false;
    plan.frames.resize(hn.size());
    for (std::size_t i = 0; i < hn.size(); ++i) {
        PlanFrame& f = plan.frames[i];
        f.stance = stance.step(hn[i], dt);
        // The head's velocity since the last frame that saw it (eq. 4.15's V_head).
        Eigen::Vector2d head_velocity = Eigen::Vector2d::Zero();
        if (hn[i].is_valid(hn::HnElement::head_position) && hn[i][hn::HnElement::head_position].allFinite()) {
            if (has_last_head) head_velocity = (hn[i][hn::HnElement::head_position] - last_head).head<2>() / dt;
            last_head = hn[i][hn::HnElement::head_position];
            has_last_head = true;
        }
        f.com = com.step(f.stance, head_velocity, dt);
        f.zmp_reference = f.com;
        f.left_foot = start.left_foot, f.right_foot = start.right_foot;
        f.left_contact = f.right_contact = true;
        f.support = support;
    }
    return plan;
}

}  // namespace mimic::balance
