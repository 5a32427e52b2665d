// Self-collision on the real robots: hrp2 (boxes and cylinders), Unitree G1 (mesh capsules,
// cylinders, spheres) and H1; the narrow phase on pairs whose depth is known in closed form.
#include "src/collision/self_collision.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "formats/format_error.hpp"
#include "src/collision/gjk_epa.hpp"
#include "src/collision/mesh_capsule.hpp"
#include "src/collision/penetration.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "tests/test_support.hpp"

namespace mimic::collision {
namespace {

const char* kG1 = "robots/unitree_g1/g1_29dof_rev_1_0.urdf";
const char* kH1 = "robots/unitree_h1/h1_description/urdf/h1.urdf";
constexpr double kPi = std::numbers::pi;

std::string hrp2_path() { return test::source_dir() + "/samples/robots/hrp2.urdf"; }

// Base at the origin, identity orientation, every joint 0 (not clamped into the limits).
Eigen::VectorXd zero_posture(const robot::RobotModel& model) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq);
    q[3] = 1.0;
    return q;
}

void set_joint(const robot::RobotModel& model, Eigen::VectorXd& q, const std::string& joint, double value) {
    q[model.joints[static_cast<std::size_t>(model.joint_index(joint))].iq] = value;
}

Eigen::VectorXd hrp2_half_sitting(const robot::RobotModel& model) {
    nlohmann::json posture;
    std::ifstream(test::source_dir() + "/samples/robots/hrp2.half_sitting.json") >> posture;
    Eigen::VectorXd q = zero_posture(model);
    for (const auto& [name, value] : posture.at("joints").items()) set_joint(model, q, name, value.get<double>());
    return q;
}

const SelfCollisionResult& check_at(const robot::RobotModel& model, SelfCollisionChecker& checker,
                                    robot::RobotData& data, const Eigen::VectorXd& q) {
    robot::forward_kinematics(model, data, q);
    return checker.check(data);
}

PairRule rule_of(const SelfCollisionChecker& checker, const std::string& a, const std::string& b) {
    const auto& links = checker.collision_model().links;
    for (const LinkPair& p : checker.link_pairs()) {
        const std::string& na = links[static_cast<std::size_t>(p.a)].name;
        const std::string& nb = links[static_cast<std::size_t>(p.b)].name;
        if ((na == a && nb == b) || (na == b && nb == a)) return p.rule;
    }
    ADD_FAILURE() << "no pair " << a << " " << b;
    return PairRule::Tested;
}

ConvexShape box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
    ConvexShape s;
    s.kind = ShapeKind::Box;
    s.p = centre;
    s.R = R;
    s.half_extents = half;
    return s;
}

ConvexShape round_shape(ShapeKind kind, const Eigen::Vector3d& centre, double radius, double half_length,
                        const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
    ConvexShape s;
    s.kind = kind;
    s.p = centre;
    s.R = R;
    s.radius = radius;
    s.half_length = half_length;
    return s;
}

Eigen::Matrix3d rot_x(double angle) { return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

// ---- narrow phase on pairs with a known answer ----

TEST(NarrowPhase, SpheresAndCapsulesByDistance) {
    const ConvexShape s1 = round_shape(ShapeKind::Sphere, {0, 0, 0}, 0.1, 0.0);
    const ConvexShape s2 = round_shape(ShapeKind::Sphere, {0.15, 0, 0}, 0.08, 0.0);
    EXPECT_NEAR(penetration_depth(s1, s2), 0.03, 1e-12);
    EXPECT_NEAR(penetration_depth(s1, s2, 0.01), 0.04, 1e-12);
    // Crossed capsules (axes z and x through points 0.1 apart along y): depth r1 + r2 - 0.1.
    const ConvexShape c1 = round_shape(ShapeKind::Capsule, {0, 0, 0}, 0.06, 0.2);
    const ConvexShape c2 = round_shape(ShapeKind::Capsule, {0, 0.1, 0}, 0.05, 0.3,
                                       Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix());
    EXPECT_NEAR(penetration_depth(c1, c2), 0.01, 1e-12);
    // Parallel capsules end to end, 0.02 gap between the caps.
    const ConvexShape c3 = round_shape(ShapeKind::Capsule, {0, 0, 0.2 + 0.06 + 0.02 + 0.05 + 0.1}, 0.05, 0.1);
    EXPECT_NEAR(penetration_depth(c1, c3), -0.02, 1e-12);
}

TEST(NarrowPhase, BoxesBySeparatingAxes) {
    const ConvexShape a = box({0, 0, 0}, {0.1, 0.2, 0.3});
    EXPECT_NEAR(penetration_depth(a, box({0.15, 0, 0}, {0.1, 0.1, 0.1})), 0.05, 1e-12);
    EXPECT_LT(penetration_depth(a, box({0.25, 0, 0}, {0.1, 0.1, 0.1})), 0.0);
    // A cube turned 45 deg about x, corner-first into a's +y face: its corner reaches
    // 0.1 sqrt(2) beyond its centre along y.
    const double reach = 0.1 * std::sqrt(2.0);
    EXPECT_NEAR(penetration_depth(a, box({0, 0.2 + reach - 0.03, 0}, {0.1, 0.1, 0.1}, rot_x(kPi / 4))), 0.03, 1e-12);
    // Sphere inside near the +x face: leaves through it.
    EXPECT_NEAR(penetration_depth(round_shape(ShapeKind::Sphere, {0.08, 0, 0}, 0.05, 0.0), a), 0.07, 1e-12);
}

TEST(NarrowPhase, CylindersByGjkEpaMatchHandDepths) {
    // Cylinder r 0.05, length 0.2, axis z, its flat end 0.03 into a box's top face.
    const ConvexShape slab = box({0, 0, 0}, {0.3, 0.3, 0.1});
    const ConvexShape upright = round_shape(ShapeKind::Cylinder, {0, 0, 0.1 + 0.1 - 0.03}, 0.05, 0.1);
    EXPECT_NEAR(penetration_depth(slab, upright), 0.03, 1e-6);
    // Lying cylinder (axis x): its side 0.02 into the top face.
    const ConvexShape lying = round_shape(ShapeKind::Cylinder, {0.1, 0, 0.1 + 0.05 - 0.02}, 0.05, 0.1,
                                          Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix());
    EXPECT_NEAR(penetration_depth(lying, slab), 0.02, 1e-5);
    // Tilted 30 deg about x: the rim point lowest is 0.1 cos30 + 0.05 sin30 below the centre.
    const double below = 0.1 * std::cos(kPi / 6) + 0.05 * std::sin(kPi / 6);
    const ConvexShape tilted = round_shape(ShapeKind::Cylinder, {0, 0, 0.1 + below - 0.015}, 0.05, 0.1, rot_x(kPi / 6));
    EXPECT_NEAR(penetration_depth(tilted, slab), 0.015, 1e-5);
    // Two coaxial cylinders overlapping 0.04 end to end; the same centred (GJK's segment blow-up).
    const ConvexShape c1 = round_shape(ShapeKind::Cylinder, {0, 0, 0}, 0.05, 0.1);
    const ConvexShape c2 = round_shape(ShapeKind::Cylinder, {0, 0, 0.16}, 0.03, 0.1);
    EXPECT_NEAR(penetration_depth(c1, c2), 0.04, 1e-5);
    // Centred: every radial direction is a minimum (a circle of them), where EPA converges slowest;
    // it stops at its iteration cap 0.2 mm short of 0.08.
    EXPECT_NEAR(penetration_depth(c1, round_shape(ShapeKind::Cylinder, {0, 0, 0}, 0.03, 0.04)), 0.08, 5e-4);
    // Apart by 1 mm side to side: no depth, but within a 2 mm margin they touch by 1 mm.
    const ConvexShape side = round_shape(ShapeKind::Cylinder, {0.081, 0, 0}, 0.03, 0.1);
    EXPECT_EQ(penetration_depth(c1, side), 0.0);
    EXPECT_NEAR(penetration_depth(c1, side, 0.002), 0.001, 1e-5);
    // Capsule against box goes through GJK/EPA too: a capsule lying 0.01 into the top face.
    const ConvexShape capsule = round_shape(ShapeKind::Capsule, {0, 0, 0.1 + 0.04 - 0.01}, 0.04, 0.1,
                                            Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix());
    EXPECT_NEAR(penetration_depth(capsule, slab), 0.01, 2e-5);
}

TEST(NarrowPhase, RandomPairsAgreeWithBoxSatAndSphereDistance) {
    // GJK/EPA against the closed forms on the pairs both can do: same yes/no, same depth.
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0), size(0.02, 0.15);
    int overlapping = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        const Eigen::Quaterniond qa = Eigen::Quaterniond::UnitRandom(), qb = Eigen::Quaterniond::UnitRandom();
        (void)u(rng);
        const ConvexShape a = box({0, 0, 0}, {size(rng), size(rng), size(rng)}, qa.toRotationMatrix());
        const ConvexShape b = trial % 2 ? box(0.25 * Eigen::Vector3d(u(rng), u(rng), u(rng)),
                                              {size(rng), size(rng), size(rng)}, qb.toRotationMatrix())
                                        : round_shape(ShapeKind::Sphere, 0.25 * Eigen::Vector3d(u(rng), u(rng), u(rng)),
                                                      size(rng), 0.0);
        const double closed = penetration_depth(a, b);
        const double general = gjk_epa_depth(a, b, 0.0);
        if (closed > 1e-6) {
            ++overlapping;
            EXPECT_NEAR(general, closed, 2e-5) << "trial " << trial;
        } else if (closed < -1e-6) {
            EXPECT_EQ(general, 0.0) << "trial " << trial;
        }
    }
    EXPECT_GT(overlapping, 300);
}

// ---- mesh proxies ----

TEST(MeshCapsule, G1ThighCapsuleCoversEveryVertex) {
    MIMIC_REQUIRE_FILE(path, test::data_file("robots/unitree_g1/meshes/left_hip_roll_link.STL"));
    const std::vector<Eigen::Vector3d> v = load_mesh_vertices(path, Eigen::Vector3d::Ones());
    ASSERT_GT(v.size(), 100u);
    const CapsuleFit fit = fit_capsule(v);
    double worst = -1.0;
    for (const Eigen::Vector3d& p : v) {
        const double t = std::clamp((p - fit.centre).dot(fit.axis), -fit.half_length, fit.half_length);
        worst = std::max(worst, (p - (fit.centre + t * fit.axis)).norm() - fit.radius);
    }
    EXPECT_LE(worst, 1e-9);
    EXPECT_GT(fit.radius, 0.01);
    EXPECT_LT(fit.radius, 0.2);
    EXPECT_THROW(load_mesh_vertices("/nonexistent.stl", Eigen::Vector3d::Ones()), FormatError);
}

// ---- whole robots ----

// hrp2's right arm straight down, rolled in (about x) by theta at the shoulder, elbow bent 90 deg so
// the forearm points forward. In the chest frame (CHEST_LINK1) the shoulder is at y = -0.25 and
// 0.38 above the pitch axis, the chest box's right face at y = -0.15 (0.3 wide, from 0.14 above the
// axis up). The forearm (radius 0.05, along x from the elbow at y = -0.25 + 0.25 sin(theta), 0.145
// above the axis at theta = 0.35) reaches y = -0.25 + 0.25 sin(theta) + 0.05, inside that face, so
// its depth is 0.25 sin(theta) + 0.05 - 0.10. The upper arm's lower cylinder (radius 0.05, down to
// the elbow) reaches -0.25 + 0.25 sin(theta) + 0.05 cos(theta) at its rim: 0.25 sin(theta) +
// 0.05 cos(theta) - 0.10 deep; its upper cylinder (radius 0.0605, 0.12 long) stays outside.
TEST(SelfCollision, Hrp2RightArmRolledIntoChestHasTheHandComputedDepths) {
    const robot::RobotModel model = robot::load_urdf_file(hrp2_path());
    const Eigen::VectorXd half_sitting = hrp2_half_sitting(model);
    SelfCollisionChecker checker(model, half_sitting);
    robot::RobotData data(model);
    EXPECT_EQ(rule_of(checker, "CHEST_LINK1", "RARM_LINK2"), PairRule::Tested);
    EXPECT_EQ(rule_of(checker, "CHEST_LINK1", "RARM_LINK0"), PairRule::Adjacent);
    EXPECT_EQ(rule_of(checker, "RARM_LINK2", "RARM_LINK3"), PairRule::Adjacent);

    const double theta = 0.35;
    Eigen::VectorXd q = half_sitting;
    for (const char* j : {"RARM_JOINT0", "RARM_JOINT2", "RARM_JOINT4", "RARM_JOINT5"}) set_joint(model, q, j, 0.0);
    set_joint(model, q, "RARM_JOINT1", theta);
    set_joint(model, q, "RARM_JOINT3", -kPi / 2);
    const SelfCollisionResult& r = check_at(model, checker, data, q);
    const double forearm = 0.25 * std::sin(theta) + 0.05 - 0.10;                     // 0.035717
    const double upper_arm = 0.25 * std::sin(theta) + 0.05 * std::cos(theta) - 0.10;  // 0.032680
    EXPECT_TRUE(r.colliding);
    EXPECT_EQ(r.link_a, "CHEST_LINK1");
    EXPECT_EQ(r.link_b, "RARM_LINK3");
    EXPECT_NEAR(r.max_depth_m, forearm, 1e-5);
    EXPECT_EQ(r.pairs_in_contact, 2);
    const auto names = checker.tested_pair_names();
    int upper = -1;
    for (std::size_t k = 0; k < names.size(); ++k)
        if (names[k] == std::make_pair(std::string("CHEST_LINK1"), std::string("RARM_LINK2"))) upper = static_cast<int>(k);
    ASSERT_GE(upper, 0);
    EXPECT_NEAR(checker.pair_depth(upper), upper_arm, 1e-5);

    // With a 1 cm margin every shape grows by 5 mm: a face contact is 1 cm deeper.
    SelfCollisionChecker with_margin(model, half_sitting, SelfCollisionOptions{0.01});
    const SelfCollisionResult& m = check_at(model, with_margin, data, q);
    EXPECT_TRUE(m.colliding);
    EXPECT_EQ(m.link_b, "RARM_LINK3");
    EXPECT_NEAR(m.max_depth_m, forearm + 0.01, 1e-5);
    // Rolled in only to the 10 deg the shoulder allows, the arm clears the chest.
    set_joint(model, q, "RARM_JOINT1", 10.0 * kPi / 180.0);
    EXPECT_FALSE(check_at(model, checker, data, q).colliding);
}

// hrp2's right hand driven into the front of the chest. Shoulder pitch -pi/2 + delta (upper arm
// forward, delta below horizontal), upper-arm yaw +pi/2, elbow -pi/2: the forearm then points
// across the body (+y) at x = 0.25 cos(delta) in the chest frame, and the whole arm is turned by
// delta about y. Every part's back side enters the chest's front face x = 0.19 (0.355 deep, centre
// 0.0125), well inside the face in y and z, so each depth is 0.19 - (its smallest x):
//   forearm cylinder r 0.05:           0.19 - (0.25 cos d - 0.05)
//   wrist cylinder r 0.04:             0.19 - (0.25 cos d - 0.04)
//   hand box (0.08 along -x, 0.05 along z, turned by d): 0.19 - (0.21 cos d - 0.025 sin d)
//   fingers box (0.04 further back, 0.02 x 0.03):         0.19 - (0.20 cos d - 0.015 sin d)
// At delta = 0.5 the fingers are deepest.
TEST(SelfCollision, Hrp2RightHandIntoChestIsTheDeepestPair) {
    const robot::RobotModel model = robot::load_urdf_file(hrp2_path());
    const Eigen::VectorXd half_sitting = hrp2_half_sitting(model);
    SelfCollisionChecker checker(model, half_sitting);
    robot::RobotData data(model);
    const double d = 0.5;
    Eigen::VectorXd q = half_sitting;
    set_joint(model, q, "RARM_JOINT0", -kPi / 2 + d);
    set_joint(model, q, "RARM_JOINT1", 0.0);
    set_joint(model, q, "RARM_JOINT2", kPi / 2);
    set_joint(model, q, "RARM_JOINT3", -kPi / 2);
    set_joint(model, q, "RARM_JOINT4", 0.0);
    set_joint(model, q, "RARM_JOINT5", 0.0);
    const SelfCollisionResult& r = check_at(model, checker, data, q);
    EXPECT_TRUE(r.colliding);
    EXPECT_EQ(r.link_a, "CHEST_LINK1");
    EXPECT_EQ(r.link_b, "RHAND_LINK0");
    EXPECT_NEAR(r.max_depth_m, 0.19 - 0.20 * std::cos(d) + 0.015 * std::sin(d), 1e-5);  // 0.021675
    EXPECT_EQ(r.pairs_in_contact, 4);
    const std::map<std::string, double> expected{{"RARM_LINK3", 0.24 - 0.25 * std::cos(d)},
                                                 {"RARM_LINK4", 0.23 - 0.25 * std::cos(d)},
                                                 {"RARM_LINK5", 0.19 - 0.21 * std::cos(d) + 0.025 * std::sin(d)}};
    const auto names = checker.tested_pair_names();
    int found = 0;
    for (std::size_t k = 0; k < names.size(); ++k) {
        if (names[k].first != "CHEST_LINK1" || !expected.count(names[k].second)) continue;
        ++found;
        EXPECT_NEAR(checker.pair_depth(static_cast<int>(k)), expected.at(names[k].second), 1e-5) << names[k].second;
    }
    EXPECT_EQ(found, 3);
}

TEST(SelfCollision, Hrp2HalfSittingIsFreeAndItsContactsAreNotTested) {
    const robot::RobotModel model = robot::load_urdf_file(hrp2_path());
    const Eigen::VectorXd half_sitting = hrp2_half_sitting(model);
    SelfCollisionChecker checker(model, half_sitting);
    robot::RobotData data(model);
    EXPECT_TRUE(checker.warnings().empty());
    EXPECT_EQ(checker.collision_model().links.size(), 31u);  // every link with a <collision>
    EXPECT_EQ(checker.link_pairs().size(), 31u * 30u / 2u);
    EXPECT_EQ(checker.collision_model().shapes.size(), 34u);
    EXPECT_EQ(checker.tested_pairs().size(), 427u);  // 465 - 30 adjacent - 8 in contact at half sitting
    const SelfCollisionResult& r = check_at(model, checker, data, half_sitting);
    EXPECT_FALSE(r.colliding);
    EXPECT_EQ(r.max_depth_m, 0.0);
    EXPECT_EQ(r.pairs_in_contact, 0);
    EXPECT_EQ(r.link_a, "");
    // The thigh cylinder's top is 15 mm below the waist box at zero; with the hip pitched 26 deg
    // forward its rim rises 11 mm into the box: in contact at half sitting, so never reported.
    EXPECT_EQ(rule_of(checker, "WAIST", "RLEG_LINK2"), PairRule::InContactAtReference);
    EXPECT_EQ(rule_of(checker, "WAIST", "RLEG_LINK0"), PairRule::Adjacent);
    EXPECT_EQ(rule_of(checker, "RLEG_LINK2", "LLEG_LINK2"), PairRule::Tested);
}

TEST(SelfCollision, G1ZeroPostureIsFreeAndLeftLegCrossingTheRightIsReported) {
    MIMIC_REQUIRE_FILE(path, test::data_file(kG1));
    const robot::RobotModel model = robot::load_urdf_file(path);
    const Eigen::VectorXd zero = zero_posture(model);
    SelfCollisionChecker checker(model, zero);
    robot::RobotData data(model);
    EXPECT_TRUE(checker.warnings().empty());
    const auto& shapes = checker.collision_model().shapes;
    // 24 meshes (21 capsules, 3 plates as boxes: the logo and both ankle pitch links), 8 foot
    // spheres, 4 shoulder cylinders.
    EXPECT_EQ(shapes.size(), 36u);
    EXPECT_EQ(std::count_if(shapes.begin(), shapes.end(),
                            [](const LinkShape& s) { return s.shape.kind == ShapeKind::Capsule; }),
              21);
    const auto logo = std::find_if(shapes.begin(), shapes.end(), [&](const LinkShape& s) {
        return checker.collision_model().links[static_cast<std::size_t>(s.link)].name == "logo_link";
    });
    ASSERT_NE(logo, shapes.end());
    EXPECT_EQ(logo->shape.kind, ShapeKind::Box);
    EXPECT_LT(logo->shape.half_extents.minCoeff(), 0.02);  // the plate's 3 cm, not a 16 cm thick capsule
    // 435 pairs - 36 adjacent (3 of them across a shapeless body) - 11 in contact at zero.
    EXPECT_EQ(checker.tested_pairs().size(), 388u);
    EXPECT_FALSE(check_at(model, checker, data, zero).colliding);

    // Left hip rolled toward the right leg (negative roll) by 0.5 rad: the left shin passes through
    // the right one.
    Eigen::VectorXd q = zero;
    set_joint(model, q, "left_hip_roll_joint", -0.5);
    const SelfCollisionResult& r = check_at(model, checker, data, q);
    EXPECT_TRUE(r.colliding);
    EXPECT_EQ(r.link_a, "left_knee_link");
    EXPECT_EQ(r.link_b, "right_knee_link");
    EXPECT_GT(r.max_depth_m, 0.05);
    EXPECT_LT(r.max_depth_m, 0.2);
    EXPECT_GE(r.pairs_in_contact, 2);
    // Rolled outward instead, the legs are apart.
    set_joint(model, q, "left_hip_roll_joint", 0.5);
    EXPECT_FALSE(check_at(model, checker, data, q).colliding);
}

TEST(SelfCollision, H1LoadsAndItsZeroPostureIsFree) {
    MIMIC_REQUIRE_FILE(path, test::data_file(kH1));
    const robot::RobotModel model = robot::load_urdf_file(path);
    EXPECT_EQ(model.collisions.size(), 23u);
    SelfCollisionChecker checker(model, zero_posture(model));
    robot::RobotData data(model);
    EXPECT_EQ(checker.collision_model().shapes.size(), 23u);
    EXPECT_EQ(checker.tested_pairs().size(), 219u);  // 253 - 34 adjacent, none touching at zero
    EXPECT_FALSE(check_at(model, checker, data, zero_posture(model)).colliding);
    Eigen::VectorXd q = zero_posture(model);
    set_joint(model, q, "left_hip_roll_joint", -0.6);
    set_joint(model, q, "right_hip_roll_joint", 0.6);
    const SelfCollisionResult& r = check_at(model, checker, data, q);
    EXPECT_TRUE(r.colliding);
    EXPECT_NE(r.link_a.find("left_"), std::string::npos);
    EXPECT_NE(r.link_b.find("right_"), std::string::npos);
}

TEST(SelfCollision, MissingMeshWarnsNamesTheLinkAndTheRestIsStillChecked) {
    MIMIC_REQUIRE_FILE(path, test::data_file(kG1));
    std::string text = test::slurp(path);
    const std::string mesh = "meshes/left_knee_link.STL";
    for (std::size_t at = text.find(mesh); at != std::string::npos; at = text.find(mesh, at))
        text.replace(at, mesh.size(), "meshes/no_such_knee.STL");
    const std::string dir = path.substr(0, path.rfind('/'));
    const robot::RobotModel model = robot::load_urdf_string(text, "g1_without_knee.urdf", dir);
    SelfCollisionChecker checker(model, zero_posture(model));
    robot::RobotData data(model);
    ASSERT_EQ(checker.warnings().size(), 1u);
    EXPECT_NE(checker.warnings()[0].find("left_knee_link"), std::string::npos) << checker.warnings()[0];
    EXPECT_NE(checker.warnings()[0].find("no_such_knee.STL"), std::string::npos);
    EXPECT_EQ(checker.collision_model().shapes.size(), 35u);
    // Without the left shin proxy the crossing is now found between other leg links.
    Eigen::VectorXd q = zero_posture(model);
    set_joint(model, q, "left_hip_roll_joint", -0.5);
    const SelfCollisionResult& r = check_at(model, checker, data, q);
    EXPECT_TRUE(r.colliding);
    EXPECT_NE(r.link_a, "left_knee_link");
    EXPECT_NE(r.link_b, "left_knee_link");
}

TEST(SelfCollision, WrongReferencePostureOrMarginIsAFormatError) {
    const robot::RobotModel model = robot::load_urdf_file(hrp2_path());
    EXPECT_THROW(SelfCollisionChecker(model, Eigen::VectorXd::Zero(3)), FormatError);
    EXPECT_THROW(SelfCollisionChecker(model, zero_posture(model), SelfCollisionOptions{-0.1}), FormatError);
    EXPECT_THROW(SelfCollisionChecker(model, zero_posture(model), SelfCollisionOptions{std::nan("")}), FormatError);
}

TEST(SelfCollision, UrdfCollisionElementsAreKeptAsWritten) {
    const robot::RobotModel model = robot::load_urdf_file(hrp2_path());
    // 31 links, the chest and both upper arms with two elements each (make_hrp2_urdf.py).
    ASSERT_EQ(model.collisions.size(), 34u);
    const auto chest_at = std::find_if(model.collisions.begin(), model.collisions.end(),
                                       [](const robot::CollisionGeometry& g) { return g.link == "CHEST_LINK1"; });
    ASSERT_TRUE(chest_at + 1 < model.collisions.end());
    const robot::CollisionGeometry& chest = *chest_at;
    EXPECT_EQ(chest.kind, robot::CollisionGeometry::Kind::Box);
    EXPECT_TRUE(chest.size.isApprox(Eigen::Vector3d(0.355, 0.3, 0.3)));
    EXPECT_TRUE(chest.origin.p.isApprox(Eigen::Vector3d(0.0125, 0.0, 0.29)));
    // The lower trunk: a cylinder lying along y (rpy 1.5708 0 0 turns z onto -y) at 0.10 m.
    const robot::CollisionGeometry& trunk = *(chest_at + 1);
    EXPECT_EQ(trunk.link, "CHEST_LINK1");
    EXPECT_EQ(trunk.kind, robot::CollisionGeometry::Kind::Cylinder);
    EXPECT_NEAR(std::abs((trunk.origin.R * Eigen::Vector3d::UnitZ()).y()), 1.0, 1e-9);
    EXPECT_TRUE(trunk.origin.p.isApprox(Eigen::Vector3d(0.0, 0.0, 0.10)));
    const auto bad = std::string(R"(<robot name="r"><link name="a"><collision><geometry><box size="1 -2 1"/>)") +
                     "</geometry></collision></link></robot>";
    EXPECT_THROW(robot::load_urdf_string(bad, "bad.urdf"), FormatError);
}

}  // namespace
}  // namespace mimic::collision
