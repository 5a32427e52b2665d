// Does the collision model flag only contacts the real robot can make? Every joint of hrp2 is swept
// across its whole range from half sitting (the others held), and pairs of neighbouring joints
// (chest pitch with hip pitch, chest yaw with chest pitch, ...) over the grid of both ranges; the G1
// and H1 the same way from their zero posture. Links close in the tree (at most three joints apart:
// the waist and the chest, the chest and an upper arm, the waist and a thigh) must never be
// flagged: their proxies come that close only because of how they are shaped, since the joint
// ranges of hrp2 (Kaneko et al. 2004) are set so that such neighbours clear each other. The pairs
// further apart that single-joint sweeps do flag are checked by kind (legs crossing, a hand at the
// hip). The G1's ranges do let close links meet (an arm across its own torso), so its list is pinned
// instead; docs/self-collision.md says which are real and which may be the capsules.
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/collision/self_collision.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "tests/test_support.hpp"

namespace mimic::collision {
namespace {

const char* kG1 = "robots/unitree_g1/g1_29dof_rev_1_0.urdf";
const char* kH1 = "robots/unitree_h1/h1_description/urdf/h1.urdf";

Eigen::VectorXd zero_posture(const robot::RobotModel& model) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq);
    q[3] = 1.0;
    return q;
}

int iq_of(const robot::RobotModel& model, const std::string& joint) {
    return model.joints[static_cast<std::size_t>(model.joint_index(joint))].iq;
}

Eigen::VectorXd hrp2_half_sitting(const robot::RobotModel& model) {
    nlohmann::json posture;
    std::ifstream(test::source_dir() + "/samples/robots/hrp2.half_sitting.json") >> posture;
    Eigen::VectorXd q = zero_posture(model);
    for (const auto& [name, value] : posture.at("joints").items()) q[iq_of(model, name)] = value.get<double>();
    return q;
}

// Number of joints between two bodies in the kinematic tree.
int tree_distance(const robot::RobotModel& model, int a, int b) {
    std::vector<int> up_a;
    for (int x = a; x >= 0; x = model.bodies[static_cast<std::size_t>(x)].parent) up_a.push_back(x);
    int steps_b = 0;
    for (int x = b; x >= 0; x = model.bodies[static_cast<std::size_t>(x)].parent, ++steps_b) {
        const auto it = std::find(up_a.begin(), up_a.end(), x);
        if (it != up_a.end()) return static_cast<int>(it - up_a.begin()) + steps_b;
    }
    return 1 << 20;
}

struct Flagged {
    double depth = 0.0;
    std::string where;  // the joint values of the deepest posture
};

// Deepest penetration per flagged link pair ("A / B") over a sweep.
using Flags = std::map<std::string, Flagged>;

class Sweeper {
public:
    Sweeper(const robot::RobotModel& model, const Eigen::VectorXd& reference)
        : model_(model), reference_(reference), checker_(model, reference), data_(model) {}

    // Every joint in `joints` across its range on a grid of `steps` values each (the others at the
    // reference posture); adds what is flagged to `flags`.
    void sweep(const std::vector<std::string>& joints, int steps, Flags& flags) {
        std::vector<int> index(joints.size(), 0);
        Eigen::VectorXd q = reference_;
        while (true) {
            std::string where;
            for (std::size_t k = 0; k < joints.size(); ++k) {
                const robot::Joint& j = model_.joints[static_cast<std::size_t>(model_.joint_index(joints[k]))];
                const double t = steps > 1 ? double(index[k]) / (steps - 1) : 0.0;
                q[j.iq] = j.lower + t * (j.upper - j.lower);
                where += (where.empty() ? "" : ", ") + joints[k] + " " + std::to_string(q[j.iq]);
            }
            robot::forward_kinematics(model_, data_, q);
            checker_.check(data_);
            const auto& links = checker_.collision_model().links;
            for (std::size_t p = 0; p < checker_.tested_pairs().size(); ++p) {
                const double depth = checker_.pair_depth(static_cast<int>(p));
                if (!(depth > 0.0)) continue;
                const LinkPair& lp = checker_.tested_pairs()[p];
                const std::string name = links[static_cast<std::size_t>(lp.a)].name + " / " +
                                         links[static_cast<std::size_t>(lp.b)].name;
                Flagged& f = flags[name];
                if (depth > f.depth) f = Flagged{depth, where};
            }
            std::size_t k = 0;
            while (k < joints.size() && ++index[k] == steps) index[k++] = 0;
            if (k == joints.size()) break;
        }
    }

    // Flagged pairs whose links are at most `joints_apart` joints apart in the tree.
    std::vector<std::string> close_in_tree(const Flags& flags, int joints_apart) const {
        std::vector<std::string> out;
        const auto& links = checker_.collision_model().links;
        for (const LinkPair& lp : checker_.tested_pairs()) {
            const std::string name = links[static_cast<std::size_t>(lp.a)].name + " / " +
                                     links[static_cast<std::size_t>(lp.b)].name;
            if (!flags.count(name)) continue;
            if (tree_distance(model_, links[static_cast<std::size_t>(lp.a)].body,
                              links[static_cast<std::size_t>(lp.b)].body) <= joints_apart)
                out.push_back(name + " (" + std::to_string(flags.at(name).depth) + " m at " + flags.at(name).where + ")");
        }
        return out;
    }

    const SelfCollisionChecker& checker() const { return checker_; }

private:
    const robot::RobotModel& model_;
    Eigen::VectorXd reference_;
    SelfCollisionChecker checker_;
    robot::RobotData data_;
};

// Prints a sweep's flags when MIMIC_PRINT_SWEEPS is set (the tables of docs/self-collision.md).
void print(const std::string& title, const Flags& flags) {
    if (std::getenv("MIMIC_PRINT_SWEEPS") == nullptr) return;
    std::cout << title << ": " << flags.size() << " pairs\n";
    for (const auto& [pair, f] : flags) std::cout << "  " << pair << "  " << f.depth << " m at " << f.where << "\n";
}

std::set<std::string> names(const Flags& flags) {
    std::set<std::string> out;
    for (const auto& [pair, f] : flags) out.insert(pair);
    return out;
}

Flags single_joint_sweeps(Sweeper& sweeper, const robot::RobotModel& model, int steps) {
    Flags flags;
    for (const robot::Joint& j : model.joints) sweeper.sweep({j.name}, steps, flags);
    return flags;
}

TEST(CollisionSweep, Hrp2SingleJointsFlagOnlyContactsTheRealRobotMakes) {
    const robot::RobotModel model = robot::load_urdf_file(test::source_dir() + "/samples/robots/hrp2.urdf");
    Sweeper sweeper(model, hrp2_half_sitting(model));
    const Flags flags = single_joint_sweeps(sweeper, model, 91);
    print("hrp2 single joints", flags);
    EXPECT_TRUE(sweeper.close_in_tree(flags, 3).empty()) << ::testing::PrintToString(sweeper.close_in_tree(flags, 3));
    // What is flagged: a leg crossing the other (hip roll and yaw inward), and a hanging hand or
    // wrist brushing the hip or thigh as the shoulder rolls in by its 10 deg (half sitting's elbow
    // holds the forearm in front of the hip). Before the chest, forearm and upper-arm proxies were
    // reshaped, the chest pitch alone put CHEST_LINK1 11 cm into the WAIST and the wrist pitch alone
    // folded each hand 2 cm into its forearm.
    for (const std::string& pair : names(flags)) {
        const bool legs_crossing = pair.find("RLEG") != std::string::npos && pair.find("LLEG") != std::string::npos;
        const bool hand_at_hip = (pair.find("ARM") != std::string::npos || pair.find("HAND") != std::string::npos) &&
                                 (pair.find("LEG") != std::string::npos || pair.find("WAIST") != std::string::npos);
        EXPECT_TRUE(legs_crossing || hand_at_hip) << pair;
    }
    EXPECT_EQ(flags.size(), 20u);
    EXPECT_EQ(flags.count("WAIST / CHEST_LINK1"), 0u);
}

TEST(CollisionSweep, Hrp2NeighbouringJointPairsNeverFlagCloseLinks) {
    const robot::RobotModel model = robot::load_urdf_file(test::source_dir() + "/samples/robots/hrp2.urdf");
    Sweeper sweeper(model, hrp2_half_sitting(model));
    const std::vector<std::vector<std::string>> pairs = {
        {"CHEST_JOINT0", "CHEST_JOINT1"}, {"CHEST_JOINT1", "RLEG_JOINT2"}, {"CHEST_JOINT1", "LLEG_JOINT2"},
        {"RLEG_JOINT1", "RLEG_JOINT2"},   {"RLEG_JOINT0", "RLEG_JOINT2"},  {"RLEG_JOINT2", "RLEG_JOINT3"},
        {"HEAD_JOINT0", "HEAD_JOINT1"},   {"RARM_JOINT0", "RARM_JOINT1"},  {"RARM_JOINT1", "RARM_JOINT2"},
        {"CHEST_JOINT1", "HEAD_JOINT1"},  {"CHEST_JOINT1", "RARM_JOINT1"}, {"LARM_JOINT0", "LARM_JOINT1"}};
    for (const auto& joints : pairs) {
        Flags flags;
        sweeper.sweep(joints, 31, flags);
        print("hrp2 " + joints[0] + " x " + joints[1], flags);
        EXPECT_TRUE(sweeper.close_in_tree(flags, 3).empty())
            << joints[0] << " x " << joints[1] << ": " << ::testing::PrintToString(sweeper.close_in_tree(flags, 3));
    }
}

// Single-joint sweeps of a Unitree robot from its zero posture: what is flagged, and the names of
// the flagged pairs at most three joints apart.
struct ZeroSweep {
    Flags flags;
    std::vector<std::string> close;
};
ZeroSweep sweep_from_zero(const std::string& path, const std::string& title) {
    const robot::RobotModel model = robot::load_urdf_file(path);
    Sweeper sweeper(model, zero_posture(model));
    ZeroSweep out{single_joint_sweeps(sweeper, model, 91), {}};
    print(title, out.flags);
    for (const std::string& c : sweeper.close_in_tree(out.flags, 3)) out.close.push_back(c.substr(0, c.find(" (")));
    return out;
}

TEST(CollisionSweep, G1SingleJoints) {
    MIMIC_REQUIRE_FILE(path, test::data_file(kG1));
    const ZeroSweep sweep = sweep_from_zero(path, "G1 single joints");
    // The G1's ranges let close links meet (docs/self-collision.md, "Joint sweeps"): an upper arm
    // rolled or pitched across the torso's logo and head (real: the arm's range reaches through the
    // trunk unless the other shoulder joints move it clear), the shin at full knee flexion against the
    // hip roll and pitch motors (a squat's contact), and two wrist contacts of a few millimetres at the
    // end of a range that the covering capsules may cause. This list pins them.
    const std::vector<std::string> expected = {
        "left_hip_pitch_link / left_knee_link",         "left_hip_roll_link / left_knee_link",
        "right_hip_pitch_link / right_knee_link",       "right_hip_roll_link / right_knee_link",
        "logo_link / left_shoulder_roll_link",          "logo_link / left_shoulder_yaw_link",
        "logo_link / right_shoulder_roll_link",         "logo_link / right_shoulder_yaw_link",
        "head_link / left_shoulder_roll_link",          "head_link / left_shoulder_yaw_link",
        "head_link / right_shoulder_roll_link",         "head_link / right_shoulder_yaw_link",
        "left_shoulder_yaw_link / left_wrist_roll_link", "left_elbow_link / left_wrist_yaw_link",
        "right_shoulder_yaw_link / right_wrist_roll_link", "right_elbow_link / right_wrist_yaw_link"};
    EXPECT_EQ(sweep.close, expected);
    EXPECT_EQ(sweep.flags.size(), 86u);
}

TEST(CollisionSweep, H1SingleJoints) {
    MIMIC_REQUIRE_FILE(path, test::data_file(kH1));
    const ZeroSweep sweep = sweep_from_zero(path, "H1 single joints");
    EXPECT_TRUE(sweep.close.empty()) << ::testing::PrintToString(sweep.close);
    // An elbow against the hip or the camera, a knee against a shoulder at full hip flexion, an
    // elbow across the torso at the end of the shoulder yaw: all contacts the real H1 makes.
    EXPECT_EQ(sweep.flags.size(), 7u);
}

}  // namespace
}  // namespace mimic::collision
