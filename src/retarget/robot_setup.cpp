#include "src/retarget/robot_setup.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <tuple>

#include <Eigen/Geometry>

#include "formats/format_error.hpp"
#include "src/robot/configuration.hpp"
#include "src/robot/joint_acceleration_limits.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/robot_data.hpp"
#include "src/retarget/robot_resolution.hpp"

namespace mimic::retarget {

namespace {

namespace fs = std::filesystem;

// The sole frame of a foot at the current placements: the map's sole frame, or the foot link
// translated by the sole offset.
robot::SE3 sole_pose(const robot::RobotModel& model, const robot::RobotData& data, const robot::FootElement& foot) {
    if (!foot.sole.frame.empty()) return data.oMf[std::size_t(model.frame_index(foot.sole.frame))];
    robot::SE3 pose = data.oMf[std::size_t(model.frame_index(foot.link))];
    pose.p = pose.act(foot.sole.offset);
    return pose;
}

ArmReach arm_reach(const robot::RobotModel& model, const robot::RobotData& data, int wrist_frame,
                   const Eigen::Vector3d& wrist_offset, int chest_frame) {
    std::vector<char> chest_chain(model.bodies.size(), 0);
    for (int b = model.frames[std::size_t(chest_frame)].body; b >= 0; b = model.bodies[std::size_t(b)].parent)
        chest_chain[std::size_t(b)] = 1;
    ArmReach reach;
    const Eigen::Vector3d wrist = data.oMf[std::size_t(wrist_frame)].act(wrist_offset);
    int b = model.frames[std::size_t(wrist_frame)].body;
    Eigen::Vector3d previous = wrist;
    while (b > 0 && !chest_chain[std::size_t(b)]) {
        const Eigen::Vector3d origin = data.oMi[std::size_t(b)].p;
        reach.length_m += (previous - origin).norm();
        previous = origin;
        reach.shoulder_body = b;
        if (chest_chain[std::size_t(model.bodies[std::size_t(b)].parent)]) break;
        b = model.bodies[std::size_t(b)].parent;
    }
    return reach;
}

// The arm's joint origins at the current placements, from the wrist link's body up to the first
// body below the chest (reach.shoulder_body), coincident origins (a multi-axis joint) merged; with
// each, the body whose joint sits there (the topmost of a multi-axis joint).
struct ChainPoint {
    Eigen::Vector3d p;
    int body;
};
std::vector<ChainPoint> arm_chain_points(const robot::RobotModel& model, const robot::RobotData& data,
                                         const ArmReach& reach, int wrist_frame) {
    std::vector<ChainPoint> points;
    for (int b = model.frames[std::size_t(wrist_frame)].body;; b = model.bodies[std::size_t(b)].parent) {
        const Eigen::Vector3d p = data.oMi[std::size_t(b)].p;
        if (points.empty() || (p - points.back().p).norm() > 1e-6) points.push_back({p, b});
        else points.back().body = b;
        if (b <= reach.shoulder_body) break;
    }
    return points;
}

// The elbow e and shoulder s of an arm as indices into arm_chain_points (align_arm_normal below
// says how they are found); bent false: a straight arm, or an "upper arm" that is not one.
struct ArmJoints {
    std::size_t e = 0, s = 0;
    bool bent = false;
};
ArmJoints find_arm_joints(const std::vector<ChainPoint>& points, const Eigen::Vector3d& w, const Eigen::Vector3d& forearm) {
    auto on_forearm_line = [&](const Eigen::Vector3d& p) {
        const Eigen::Vector3d d = p - w;
        return (d - d.dot(forearm) * forearm).norm() <= std::max(0.01, std::sin(5.0 * std::numbers::pi / 180.0) * d.norm());
    };
    ArmJoints j;
    while (j.e + 1 < points.size() && on_forearm_line(points[j.e + 1].p)) ++j.e;
    j.s = j.e;
    double path = 0.0;
    for (std::size_t k = j.e + 1; k < points.size(); ++k) {
        path += (points[k].p - points[k - 1].p).norm();
        if (path > 1.01 * (points[k].p - points[j.e].p).norm()) break;
        j.s = k;
    }
    const double upper = (points[j.s].p - points[j.e].p).norm(), lower = (points[j.e].p - w).norm();
    j.bent = j.s > j.e && upper >= 0.6 * lower && upper <= 2.5 * lower;
    return j;
}

// The sign of a map's arm_normal against the HN convention (eq. 3.1, docs/hn-model.md):
// N = (s - e) x (s - w) for shoulder s, elbow e, wrist w, so an elbow bending forward gives a normal
// pointing to the performer's right (forward x up). The robot's own arm at its starting posture
// must agree, otherwise every wrist target is the robot's wrist turned half a turn about the
// forearm. Returns true when the map's axis was flipped.
//
// s is the shoulder (glenohumeral) joint, the one whose child chain leads to the elbow, not the
// first body below the chest: on a skeleton with clavicles that is the sternoclavicular joint,
// and the plane clavicle - shoulder - wrist says nothing of the elbow's bend. Walking from the wrist
// towards the chest over the joint origins:
// - the elbow e is the last origin on the forearm line (the line through w along the map's
//   forearm axis, within max(1 cm, sin 5 deg of its distance to w)): G1's and hrp2's wrist joints
//   sit on that line, the character's and H1's wrist link is the forearm itself;
// - the shoulder s is the last origin of the straight run above e (path length within 1% of the
//   distance: G1's shoulder yaw and roll joints lie along the upper arm, its pitch joint 4 cm
//   medial, a clavicle off it), so (s - e) is the upper arm's direction.
// The arm counts as straight, and the forward-bending convention decides, when no origin leaves the
// forearm line or the "upper arm" found is not 0.6 to 2.5 forearms long: a straight arm with a
// clavicle would otherwise pass the clavicle off as the upper arm.
bool align_arm_normal(const robot::RobotModel& model, const robot::RobotData& data, const ArmReach& reach,
                      int wrist_frame, robot::WristElement& wrist) {
    const robot::SE3& w_pose = data.oMf[std::size_t(wrist_frame)];
    const Eigen::Vector3d w = w_pose.act(wrist.offset);
    const Eigen::Vector3d forearm = w_pose.R * wrist.forearm;
    const std::vector<ChainPoint> points = arm_chain_points(model, data, reach, wrist_frame);
    const ArmJoints j = find_arm_joints(points, w, forearm);
    // A straight arm's direction: from the wrist to the last origin on the forearm line.
    const Eigen::Vector3d arm_top = (points[j.e].p - w).norm() > 1e-3 ? points[j.e].p : points.back().p;
    // With e on the forearm line, (s - e) x (s - w) = |w - e| forearm x (s - w).
    Eigen::Vector3d n = j.bent ? Eigen::Vector3d(forearm.cross(points[j.s].p - w))
                               : Eigen::Vector3d(Eigen::Vector3d::UnitX().cross(arm_top - w));
    if (n.norm() < 1e-9) return false;
    const Eigen::Vector3d map_normal = w_pose.R * wrist.arm_normal;
    if (map_normal.dot(n) >= 0) return false;
    wrist.arm_normal = -wrist.arm_normal;
    return true;
}

// ArmReach::reach_body and reach_m: the shoulder (glenohumeral) joint of find_arm_joints and the
// upper arm + forearm from it (|s - e| + |e - w|, what the limb below it reaches stretched); for a
// straight arm, the first body below the chest and the arm's length.
void set_limb_reach(const robot::RobotModel& model, const robot::RobotData& data, int wrist_frame,
                    const robot::WristElement& wrist, ArmReach& reach) {
    const robot::SE3& w_pose = data.oMf[std::size_t(wrist_frame)];
    const Eigen::Vector3d w = w_pose.act(wrist.offset);
    const std::vector<ChainPoint> points = arm_chain_points(model, data, reach, wrist_frame);
    const ArmJoints j = find_arm_joints(points, w, w_pose.R * wrist.forearm);
    reach.reach_body = reach.shoulder_body;
    reach.reach_m = reach.length_m;
    if (!j.bent) return;
    reach.reach_body = points[j.s].body;
    reach.reach_m = (points[j.s].p - points[j.e].p).norm() + (points[j.e].p - w).norm();
}

void load_model_and_map(RobotSetup& s, const std::string& robot, const std::string& map_file) {
    ResolvedRobot r = resolve_robot(robot, map_file);
    s.model = std::move(r.model);
    s.map = std::move(r.map);
    s.urdf = r.source.urdf;
    s.map_origin = r.map_origin;
    s.map_guessed = r.guessed;
    s.map_guess = std::move(r.guess_lines);
    if (r.guessed) s.notes.push_back("robot map guessed from the URDF's link names and geometry: check it with `mimic robot inspect --frames`");
}

void place_start_posture(RobotSetup& s) {
    const robot::RobotModel& m = s.model;
    s.q_start = robot::neutral_configuration(m);
    for (const auto& [name, angle] : s.map.posture) s.q_start[m.joints[std::size_t(m.joint_index(name))].iq] = angle;
    robot::RobotData data(m);
    robot::forward_kinematics(m, data, s.q_start);
    // Face the floor frame's x: the waist's forward direction, made horizontal, turned onto +x by a
    // yaw of the base. A robot drawn with x forward turns by nothing; one whose root frame looks
    // sideways would otherwise stand across the performer's feet, which the feet-fixed stack holds.
    // Only a robot more than kFacingToleranceDeg off is turned: a character built from a take
    // faces the take's own few tenths of a degree off x, and turning it by them moved the boxing
    // validation's copy from chest 0.041 to 0.212 (tests/character_validation_test.cpp; the
    // out-of-reach stretch is path dependent).
    constexpr double kFacingToleranceDeg = 10.0;
    const Eigen::Vector3d facing = data.oMf[std::size_t(s.waist_frame)].R * s.map.waist.forward;
    const double yaw = std::atan2(facing.y(), facing.x());
    if (std::hypot(facing.x(), facing.y()) > 1e-6 && std::abs(yaw) > kFacingToleranceDeg * std::numbers::pi / 180.0) {
        const Eigen::Quaterniond turn(Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()));
        const Eigen::Quaterniond base(s.q_start[3], s.q_start[4], s.q_start[5], s.q_start[6]);
        const Eigen::Quaterniond turned = (turn * base).normalized();
        s.q_start.head<3>() = turn * Eigen::Vector3d(s.q_start.head<3>());
        s.q_start.segment<4>(3) << turned.w(), turned.x(), turned.y(), turned.z();
        robot::forward_kinematics(m, data, s.q_start);
        s.notes.push_back("the robot's waist faces " + std::to_string(yaw * 180.0 / std::numbers::pi) +
                          " deg from x at its starting posture: the base turned to face x");
    }
    const robot::SE3 left = sole_pose(m, data, s.map.left_foot);
    const robot::SE3 right = sole_pose(m, data, s.map.right_foot);
    const Eigen::Vector3d mid = 0.5 * (left.p + right.p);
    s.q_start.head<3>() -= mid;
    robot::forward_kinematics(m, data, s.q_start);
    // Sole rectangles in the foot link's frame; a guessed map has no sole size: a small default,
    // said in the notes.
    for (const robot::FootElement* foot : {&s.map.left_foot, &s.map.right_foot}) {
        double length = foot->sole.length, width = foot->sole.width;
        if (length <= 0 || width <= 0) {
            length = 0.2, width = 0.1;
            s.notes.push_back("no sole size in the map: support polygon from 0.2 x 0.1 m soles");
        }
        const bool is_left = foot == &s.map.left_foot;
        const robot::SE3 link_inverse = data.oMf[std::size_t(is_left ? s.left_foot_frame : s.right_foot_frame)].inverse();
        const robot::SE3 sole = sole_pose(m, data, *foot);
        balance::SoleShape& shape = is_left ? s.left_sole : s.right_sole;
        int c = 0;
        for (const double sx : {-0.5, 0.5}) {
            for (const double sy : {-0.5, 0.5}) {
                const Eigen::Vector3d local(foot->sole.center.x() + sx * length, foot->sole.center.y() + sy * width, 0.0);
                shape.corners[std::size_t(c++)] = link_inverse.act(sole.act(local));
            }
        }
        shape.center = link_inverse.act(sole.act(Eigen::Vector3d(foot->sole.center.x(), foot->sole.center.y(), 0.0)));
        shape.frame = link_inverse * sole;
        shape.length = length, shape.width = width;
        shape.rectangle_center = foot->sole.center;
    }
    if (s.map.height <= 0.0) {
        double top = 0.0;
        for (const auto& f : data.oMf) top = std::max(top, f.p.z());
        s.map.height = top;
        s.notes.push_back("no height in the map: using the highest link origin, " + std::to_string(top) + " m");
    }
    s.left_arm = arm_reach(m, data, s.left_wrist_frame, s.map.left_wrist.offset, s.chest_frame);
    s.right_arm = arm_reach(m, data, s.right_wrist_frame, s.map.right_wrist.offset, s.chest_frame);
    for (auto [side, reach, frame, wrist] : {std::tuple{"left", &s.left_arm, s.left_wrist_frame, &s.map.left_wrist},
                                             std::tuple{"right", &s.right_arm, s.right_wrist_frame, &s.map.right_wrist}}) {
        if (align_arm_normal(m, data, *reach, frame, *wrist)) {
            s.notes.push_back(std::string(side) + "_wrist.arm_normal of the map points against the arm-plane normal "
                              "(eq. 3.1) of the robot's arm at its starting posture: used reversed");
        }
        set_limb_reach(m, data, frame, *wrist, *reach);
    }
}

}  // namespace

std::string describe_map_guess(const RobotSetup& setup) {
    if (!setup.map_guessed) return {};
    std::string out = "robot map guessed from " + setup.urdf +
                      "'s link names and geometry (check it: mimic robot inspect " + setup.robot +
                      " --frames; give your own with --map, docs/robot-map.md):\n";
    for (const auto& line : setup.map_guess) out += "  " + line + "\n";
    return out;
}

balance::RobotFeetStart feet_start(const RobotSetup& s, const robot::RobotData& data) {
    balance::RobotFeetStart start;
    start.left_foot = data.oMf[std::size_t(s.left_foot_frame)];
    start.right_foot = data.oMf[std::size_t(s.right_foot_frame)];
    start.left_sole = s.left_sole, start.right_sole = s.right_sole;
    start.com = data.com.head<2>();
    start.com_height_m = data.com.z();
    return start;
}

RobotSetup load_robot_setup(const std::string& robot, const std::string& map_file, const std::string& stack_file) {
    RobotSetup s;
    s.robot = robot;
    load_model_and_map(s, robot, map_file);
    // A stack is a file, or the name of a built-in one (samples/stacks/<name>.json).
    const bool builtin_stack = stack_file.empty() || (stack_file.find('/') == std::string::npos &&
                                                      stack_file.find(".json") == std::string::npos &&
                                                      !std::filesystem::exists(stack_file));
    s.stack = builtin_stack ? builtin_task_stack(stack_file.empty() ? "feet_fixed" : stack_file) : read_task_stack(stack_file);
    s.stepping_stack = stack_file.empty() ? builtin_task_stack("stepping") : s.stack;
    const robot::RobotModel& m = s.model;
    s.head_frame = m.frame_index(s.map.head.link);
    s.chest_frame = m.frame_index(s.map.chest.link);
    s.waist_frame = m.frame_index(s.map.waist.link);
    s.left_wrist_frame = m.frame_index(s.map.left_wrist.link);
    s.right_wrist_frame = m.frame_index(s.map.right_wrist.link);
    s.left_foot_frame = m.frame_index(s.map.left_foot.link);
    s.right_foot_frame = m.frame_index(s.map.right_foot.link);
    const int nj = m.num_joints();
    s.q_min.resize(nj), s.q_max.resize(nj), s.v_max.resize(nj);
    for (int j = 0; j < nj; ++j) {
        const auto& jt = m.joints[std::size_t(j)];
        s.q_min[j] = jt.lower, s.q_max[j] = jt.upper, s.v_max[j] = jt.velocity > 0 ? jt.velocity : 5.0;
    }
    std::vector<char> moves_a_frame(m.bodies.size(), 0);
    for (const int f : {s.head_frame, s.chest_frame, s.waist_frame, s.left_wrist_frame, s.right_wrist_frame,
                        s.left_foot_frame, s.right_foot_frame}) {
        for (int b = m.frames[std::size_t(f)].body; b >= 0; b = m.bodies[std::size_t(b)].parent) moves_a_frame[std::size_t(b)] = 1;
    }
    s.locked.assign(std::size_t(nj), 0);
    std::string locked_names;
    for (int j = 0; j < nj; ++j) {
        if (moves_a_frame[std::size_t(m.joints[std::size_t(j)].body)]) continue;
        s.locked[std::size_t(j)] = 1;
        locked_names += (locked_names.empty() ? "" : ", ") + m.joints[std::size_t(j)].name;
    }
    if (!locked_names.empty()) s.notes.push_back("held at the starting posture (they move no mapped frame): " + locked_names);
    place_start_posture(s);
    {
        robot::RobotData data(m);
        robot::forward_kinematics(m, data, s.q_start);
        s.a_max = robot::joint_acceleration_limits(
            m, data, {m.frames[std::size_t(s.left_foot_frame)].body, m.frames[std::size_t(s.right_foot_frame)].body});
    }
    if (!m.collisions.empty()) {
        s.self_collision = std::make_shared<const collision::SelfCollisionChecker>(m, s.q_start);
        for (const auto& w : s.self_collision->warnings()) s.notes.push_back("self-collision: " + w);
    }
    return s;
}

}  // namespace mimic::retarget
