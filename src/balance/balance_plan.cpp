#include "src/balance/balance_plan.hpp"

#include <cmath>

#include <Eigen/Geometry>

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

namespace mimic::balance {

namespace {

double yaw_of(const Eigen::Matrix3d& r) { return std::atan2(r(1, 0), r(0, 0)); }

Eigen::Matrix3d rotation_z(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// The foot link's pose for a planned sole pose: the sole at (x, y, z) turned by yaw, keeping the
// tilt the sole has at the start (flat on a robot standing on a level floor).
robot::SE3 foot_link_pose(const FootPose& sole, const Eigen::Matrix3d& tilt, const SoleShape& shape) {
    const robot::SE3 sole_world{rotation_z(sole.yaw) * tilt, Eigen::Vector3d(sole.x, sole.y, sole.z)};
    return sole_world * shape.frame.inverse();
}

// Per frame, one foot's carry (robot footprint - human footprint, x y): held in a stance, blended
// by minimum jerk between consecutive footprints of the foot, the first before it and the last after.
std::vector<Eigen::Vector2d> foot_carry(const std::vector<Footprint>& footprints, Foot foot, std::size_t n) {
    std::vector<const Footprint*> own;
    for (const Footprint& f : footprints)
        if (f.foot == foot) own.push_back(&f);
    std::vector<Eigen::Vector2d> carry(n, Eigen::Vector2d::Zero());
    if (own.empty()) return carry;
    auto of = [](const Footprint* f) { return Eigen::Vector2d(f->robot.head<2>() - f->human.head<2>()); };
    for (std::size_t i = 0; i < n; ++i) {
        std::size_t k = 0;
        while (k + 1 < own.size() && own[k + 1]->begin_frame <= i) ++k;
        if (i < own[0]->begin_frame || k + 1 >= own.size() || i < own[k]->end_frame) {
            carry[i] = of(own[k]);
            continue;
        }
        // In the swing from own[k] (ends at end_frame) to own[k + 1] (begins at begin_frame).
        const double span = double(own[k + 1]->begin_frame) - double(own[k]->end_frame) + 1.0;
        const double tau = (double(i) - double(own[k]->end_frame) + 1.0) / span;
        carry[i] = of(own[k]) + minimum_jerk(tau) * (of(own[k + 1]) - of(own[k]));
    }
    return carry;
}

PlanFrame to_plan_frame(const SteppingFrame& f, const Eigen::Matrix3d& left_tilt, const Eigen::Matrix3d& right_tilt,
                        const RobotFeetStart& start) {
    PlanFrame out;
    out.left_contact = f.phase == SupportPhase::double_support || f.phase == SupportPhase::left_support;
    out.right_contact = f.phase == SupportPhase::double_support || f.phase == SupportPhase::right_support;
    out.stance = out.left_contact && out.right_contact ? Stance::double_support
                 : out.left_contact                    ? Stance::left_support
                                                       : Stance::right_support;
    out.left_foot = foot_link_pose(f.left, left_tilt, start.left_sole);
    out.right_foot = foot_link_pose(f.right, right_tilt, start.right_sole);
    out.support.assign(f.support.corner.begin(), f.support.corner.begin() + f.support.count);
    out.zmp_reference = f.zmp_ref;
    out.com = f.com;
    return out;
}

}  // namespace

BalancePlan plan_stepping_take(const std::vector<hn::HnFrame>& hn, double rate_hz, const RobotFeetStart& start,
                               const FootstepLimits& limits, SteppingOptions options, SteppingPlan* detail) {
    const robot::SE3 left_sole = start.left_foot * start.left_sole.frame;
    const robot::SE3 right_sole = start.right_foot * start.right_sole.frame;
    const double left_yaw = yaw_of(left_sole.R), right_yaw = yaw_of(right_sole.R);
    const Eigen::Matrix3d left_tilt = rotation_z(-left_yaw) * left_sole.R;
    const Eigen::Matrix3d right_tilt = rotation_z(-right_yaw) * right_sole.R;
    RobotFeet feet;
    feet.left_start = {left_sole.p.x(), left_sole.p.y(), left_yaw};
    feet.right_start = {right_sole.p.x(), right_sole.p.y(), right_yaw};
    feet.sole = {start.left_sole.length, start.left_sole.width, start.left_sole.rectangle_center};
    options.preview.com_height_m = start.com_height_m;
    options.com_start = start.com;
    SteppingPlan stepping = plan_stepping(foot_samples_from_hn(hn, Foot::left), foot_samples_from_hn(hn, Foot::right),
                                          rate_hz, feet, limits, options);

    BalancePlan plan;
    plan.mode = "stepping";
    plan.com_height_m = start.com_height_m;
    plan.steps = int(stepping.steps);
    plan.footprints = int(stepping.footprints.size());
    plan.footprints_adjusted = int(stepping.footprints_adjusted);
    plan.notes = stepping.notes;
    const std::size_t n = stepping.frames.size();
    // The upper body follows the planned CoM: the shift is the planned CoM minus the performer's
    // (HN com). Frames without
    // the HN com hold the last one; a take without it falls back to the feet's carry.
    const std::vector<Eigen::Vector2d> left_carry = foot_carry(stepping.footprints, Foot::left, n);
    const std::vector<Eigen::Vector2d> right_carry = foot_carry(stepping.footprints, Foot::right, n);
    std::vector<Eigen::Vector2d> shift(n, Eigen::Vector2d::Zero());
    bool has_com = false;
    Eigen::Vector2d human_com = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
        if (i < hn.size() && hn[i].is_valid(hn::HnElement::com) && hn[i][hn::HnElement::com].allFinite())
            human_com = hn[i][hn::HnElement::com].head<2>(), has_com = true;
        const Eigen::Vector2d belt = stepping.phases.floor_velocity * (double(i) / rate_hz);
        // The HN is in the room's frame: the CoM shift carries it onto the robot directly; the
        // footprints are in the belt's, so the carry needs the belt's motion too.
        shift[i] = has_com ? Eigen::Vector2d(stepping.frames[i].com - human_com)
                           : Eigen::Vector2d(0.5 * (left_carry[i] + right_carry[i]) - belt);
    }
    // Frames before the first HN com take the first shift.
    std::size_t first = 0;
    while (first < n && !(hn[first].is_valid(hn::HnElement::com) && hn[first][hn::HnElement::com].allFinite())) ++first;
    if (has_com)
        for (std::size_t i = 0; i < first && first < n; ++i) shift[i] = shift[first];
    plan.frames.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        PlanFrame f = to_plan_frame(stepping.frames[i], left_tilt, right_tilt, start);
        f.target_shift = shift[i];
        plan.frames.push_back(std::move(f));
    }
    // The lead-in carries frame 0's upper body with its CoM (the human's frame-0 CoM held).
    const Eigen::Vector2d com0 = n > 0 ? Eigen::Vector2d(stepping.frames[0].com - shift[0]) : Eigen::Vector2d::Zero();
    for (const SteppingFrame& sf : stepping.lead_in) {
        PlanFrame f = to_plan_frame(sf, left_tilt, right_tilt, start);
        f.target_shift = has_com ? Eigen::Vector2d(sf.com - com0) : shift.empty() ? Eigen::Vector2d::Zero() : shift[0];
        plan.lead_in.push_back(std::move(f));
    }
    if (stepping.phases.floor_velocity != Eigen::Vector2d::Zero())
        plan.notes.push_back("treadmill take: the floor moves at (" + std::to_string(stepping.phases.floor_velocity.x()) + ", " +
                             std::to_string(stepping.phases.floor_velocity.y()) +
                             ") m/s; the feet are planned on the belt and the upper body carried with them");
    if (detail) *detail = std::move(stepping);
    return plan;
}

}  // namespace mimic::balance
