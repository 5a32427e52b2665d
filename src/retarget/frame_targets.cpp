#include "src/retarget/frame_targets.hpp"

#include <numbers>

#include "src/eval/tracking_error.hpp"

namespace mimic::retarget {

double direction_error_deg(const RobotSetup& s, TargetKind kind, const Eigen::Vector3d& target, const Eigen::Vector3d& robot) {
    return eval::direction_parts(target, robot, s.stack.heading(kind)).angle * 180.0 / std::numbers::pi;
}

FrameTargets robot_features(const RobotSetup& s, const robot::RobotData& data) {
    const auto& f = data.oMf;
    FrameTargets out;
    out.left_foot = f[std::size_t(s.left_foot_frame)];
    out.right_foot = f[std::size_t(s.right_foot_frame)];
    out.com = data.com.head<2>();
    out.head_position = f[std::size_t(s.head_frame)].act(s.map.head.offset);
    out.left_wrist = f[std::size_t(s.left_wrist_frame)];
    out.left_wrist.p = out.left_wrist.act(s.map.left_wrist.offset);
    out.right_wrist = f[std::size_t(s.right_wrist_frame)];
    out.right_wrist.p = out.right_wrist.act(s.map.right_wrist.offset);
    out.chest = f[std::size_t(s.chest_frame)].R * s.map.chest.forward;
    out.waist = f[std::size_t(s.waist_frame)].R * s.map.waist.forward;
    out.head = f[std::size_t(s.head_frame)].R * s.map.head.forward;
    return out;
}

bool wrist_rotation(const Eigen::Vector3d& arm_normal, const Eigen::Vector3d& forearm, const robot::WristElement& map,
                    Eigen::Matrix3d& r) {
    if (!arm_normal.allFinite() || !forearm.allFinite() || forearm.norm() < 1e-9) return false;
    const Eigen::Vector3d v = forearm.normalized();
    Eigen::Vector3d n = arm_normal - arm_normal.dot(v) * v;
    if (n.norm() < 1e-3) return false;
    n.normalize();
    Eigen::Matrix3d capture, link;
    capture << n.cross(v), n, v;
    link << map.arm_normal.cross(map.forearm), map.arm_normal, map.forearm;
    r = capture * link.transpose();
    return true;
}

namespace {

bool valid(const hn::HnFrame& hn, hn::HnElement e) { return hn.is_valid(e) && hn[e].allFinite(); }

void update_direction(const hn::HnFrame& hn, hn::HnElement e, Eigen::Vector3d& target, int& held) {
    if (valid(hn, e) && hn[e].norm() > 1e-9) target = hn[e].normalized();
    else ++held;
}

void update_wrist(const hn::HnFrame& hn, hn::HnElement hand, hn::HnElement normal, hn::HnElement forearm, const robot::WristElement& map,
                  robot::SE3& target, int& held) {
    Eigen::Matrix3d r;
    if (valid(hn, hand) && valid(hn, normal) && valid(hn, forearm) && wrist_rotation(hn[normal], hn[forearm], map, r)) {
        target.p = hn[hand];
        target.R = r;
    } else {
        ++held;
    }
}

}  // namespace

void update_targets(const hn::HnFrame& hn, const RobotSetup& s, const Eigen::Vector3d& head_offset, FrameTargets& t,
                    HeldCounts& held) {
    if (valid(hn, hn::HnElement::head_position)) t.head_position = hn[hn::HnElement::head_position] + head_offset;
    else ++held.head_position;
    update_wrist(hn, hn::HnElement::left_hand, hn::HnElement::left_arm_normal, hn::HnElement::left_forearm, s.map.left_wrist,
                 t.left_wrist, held.left_wrist);
    update_wrist(hn, hn::HnElement::right_hand, hn::HnElement::right_arm_normal, hn::HnElement::right_forearm, s.map.right_wrist,
                 t.right_wrist, held.right_wrist);
    update_direction(hn, hn::HnElement::chest_normal, t.chest, held.chest);
    update_direction(hn, hn::HnElement::waist_forward, t.waist, held.waist);
    update_direction(hn, hn::HnElement::head_forward, t.head, held.head);
}

}  // namespace mimic::retarget
