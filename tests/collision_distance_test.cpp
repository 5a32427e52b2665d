// CollisionDistance: signed distances, witness points and normals on pairs worked out by hand, and
// the Jacobian rows against central differences of the distance on hrp2 and G1 postures.
#include "src/collision/collision_distance.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/robot/configuration.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/frame_jacobian.hpp"
#include "tests/test_support.hpp"

namespace mimic::collision {
namespace {

using V = Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

ConvexShape shape(ShapeKind kind, const V& centre, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
    ConvexShape s;
    s.kind = kind;
    s.p = centre;
    s.R = R;
    return s;
}
ConvexShape sphere(const V& centre, double r) {
    ConvexShape s = shape(ShapeKind::Sphere, centre);
    s.radius = r;
    return s;
}
ConvexShape box(const V& centre, const V& half, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
    ConvexShape s = shape(ShapeKind::Box, centre, R);
    s.half_extents = half;
    return s;
}
ConvexShape along_axis(ShapeKind kind, const V& centre, double r, double half_length, const Eigen::Matrix3d& R) {
    ConvexShape s = shape(kind, centre, R);
    s.radius = r;
    s.half_length = half_length;
    return s;
}
Eigen::Matrix3d rot(double angle, const V& axis) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

void expect_distance(const ConvexShape& a, const ConvexShape& b, double distance, const V& point_a, const V& point_b,
                     const V& normal, double tolerance) {
    ShapeDistance d;
    shape_distance(a, b, d);
    EXPECT_NEAR(d.distance, distance, tolerance);
    EXPECT_LT((d.point_a - point_a).norm(), tolerance) << d.point_a.transpose();
    EXPECT_LT((d.point_b - point_b).norm(), tolerance) << d.point_b.transpose();
    EXPECT_LT((d.normal - normal).norm(), tolerance) << d.normal.transpose();
    EXPECT_NEAR(d.normal.dot(d.point_b - d.point_a), d.distance, 1e-12);  // the stated identity
    // Swapped, the same distance with the points swapped and the normal reversed.
    ShapeDistance r;
    shape_distance(b, a, r);
    EXPECT_NEAR(r.distance, distance, tolerance);
    EXPECT_LT((r.point_a - point_b).norm(), tolerance);
    EXPECT_LT((r.normal + normal).norm(), tolerance);
}

TEST(ShapeDistance, SpheresAndCapsulesApartAndOverlapping) {
    expect_distance(sphere(V(0, 0, 0), 0.1), sphere(V(0.5, 0, 0), 0.2), 0.2, V(0.1, 0, 0), V(0.3, 0, 0), V::UnitX(), 1e-12);
    expect_distance(sphere(V(0, 0, 0), 0.1), sphere(V(0, 0.25, 0), 0.2), -0.05, V(0, 0.1, 0), V(0, 0.05, 0), V::UnitY(), 1e-12);
    // Two crossed capsules: core segments along x at z = 0 and along y at z = 0.3 (closest at the
    // crossing): 0.3 - 0.05 - 0.04.
    const Eigen::Matrix3d to_x = rot(kPi / 2, V::UnitY()), to_y = rot(kPi / 2, V::UnitX());
    expect_distance(along_axis(ShapeKind::Capsule, V(0, 0, 0), 0.05, 0.2, to_x),
                    along_axis(ShapeKind::Capsule, V(0.1, 0.05, 0.3), 0.04, 0.2, to_y), 0.21, V(0.1, 0, 0.05),
                    V(0.1, 0, 0.26), V::UnitZ(), 1e-12);
}

TEST(ShapeDistance, BoxesCapsulesAndCylindersByGjk) {
    // Sphere beside a box face, then the end of a capsule lying along x.
    const ConvexShape b = box(V(0, 0, 0), V(0.1, 0.2, 0.3));
    expect_distance(b, sphere(V(0.5, 0.05, 0.1), 0.1), 0.3, V(0.1, 0.05, 0.1), V(0.4, 0.05, 0.1), V::UnitX(), 1e-9);
    expect_distance(b, along_axis(ShapeKind::Capsule, V(0.5, 0.05, 0), 0.05, 0.2, rot(kPi / 2, V::UnitY())), 0.15,
                    V(0.1, 0.05, 0), V(0.25, 0.05, 0), V::UnitX(), 1e-9);
    // A cube (half side h) turned so that its corner (-h, -h, -h) points straight down: that corner
    // is h sqrt(3) below the centre, above the box's top face.
    const double h = 0.05;
    const Eigen::Matrix3d corner_down =
        Eigen::Quaterniond::FromTwoVectors(V(-1, -1, -1).normalized(), V(0, 0, -1)).toRotationMatrix();
    expect_distance(b, box(V(0.02, 0.1, 0.6), V(h, h, h), corner_down), 0.3 - h * std::sqrt(3.0), V(0.02, 0.1, 0.3),
                    V(0.02, 0.1, 0.6 - h * std::sqrt(3.0)), V::UnitZ(), 1e-9);
    // A cylinder (radius 0.05, half length 0.1) tilted 30 deg about y above the box: its lowest rim
    // point is at x = -0.1 sin30 + 0.05 cos30, z = 0.5 - 0.1 cos30 - 0.05 sin30.
    const double s30 = 0.5, c30 = std::sqrt(3.0) / 2;
    const V rim(-0.1 * s30 + 0.05 * c30, 0.0, 0.5 - 0.1 * c30 - 0.05 * s30);
    expect_distance(b, along_axis(ShapeKind::Cylinder, V(0, 0, 0.5), 0.05, 0.1, rot(kPi / 6, V::UnitY())),
                    rim.z() - 0.3, V(rim.x(), 0, 0.3), rim, V::UnitZ(), 1e-9);
}

TEST(ShapeDistance, PenetrationGivesDepthNormalAndDeepestPoints) {
    const ConvexShape b = box(V(0, 0, 0), V(0.1, 0.2, 0.3));
    // Sphere centre outside the box, 5 cm into it: exact from the core (the centre).
    expect_distance(b, sphere(V(0.15, 0, 0.1), 0.1), -0.05, V(0.1, 0, 0.1), V(0.05, 0, 0.1), V::UnitX(), 1e-12);
    // Centre inside the box (EPA): out through the nearest face x = 0.1, depth 0.02 + 0.05.
    expect_distance(b, sphere(V(0.08, 0, 0.05), 0.05), -0.07, V(0.1, 0, 0.05), V(0.03, 0, 0.05), V::UnitX(), 1e-5);
    // Two boxes overlapping by 0.05 along x (0.18 in y, 0.29 in z): the witness points lie on the
    // faces x = 0.1 and x = 0.05 (where on them is not unique).
    ShapeDistance d;
    shape_distance(b, box(V(0.15, 0.02, 0.01), V(0.1, 0.1, 0.1)), d);
    EXPECT_NEAR(d.distance, -0.05, 1e-6);
    EXPECT_LT((d.normal - V::UnitX()).norm(), 1e-6);
    EXPECT_NEAR(d.point_a.x(), 0.1, 1e-6);
    EXPECT_NEAR(d.point_b.x(), 0.05, 1e-6);
}

// --- on the robots ---

Eigen::VectorXd zero_posture(const robot::RobotModel& model) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq);
    q[3] = 1.0;
    return q;
}

Eigen::VectorXd hrp2_half_sitting(const robot::RobotModel& model) {
    nlohmann::json posture;
    std::ifstream(test::source_dir() + "/samples/robots/hrp2.half_sitting.json") >> posture;
    Eigen::VectorXd q = zero_posture(model);
    for (const auto& [name, value] : posture.at("joints").items())
        q[model.joints[static_cast<std::size_t>(model.joint_index(name))].iq] = value.get<double>();
    return q;
}

double distance_of(CollisionDistance& distances, const robot::RobotModel& model, robot::RobotData& data,
                   const Eigen::VectorXd& q, int pair) {
    robot::forward_kinematics(model, data, q);
    for (const PairDistance& p : distances.compute(data))
        if (p.pair == pair) return p.distance;
    return std::nan("");
}

// Random postures around `reference` (a share s of a uniform draw within the limits), a random base
// pose too; every active pair apart by more than 1 mm: row . e_k against the central difference of
// the distance along e_k (v's base directions included). Returns the number of rows compared.
int compare_rows_with_finite_differences(const robot::RobotModel& model, const Eigen::VectorXd& reference, int postures,
                                         unsigned seed) {
    const SelfCollisionChecker checker(model, reference);
    CollisionDistance distances(checker, CollisionDistanceOptions{0.3});
    robot::RobotData data(model), probe(model);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Eigen::RowVectorXd row(model.nv);
    Eigen::VectorXd dv = Eigen::VectorXd::Zero(model.nv), q_plus(model.nq), q_minus(model.nq);
    // GJK stops within about 1e-10 m of the distance on curved pairs (a cylinder's rim against a
    // box or another rim); central differences over 1e-4 keep that noise near 1e-6, and their
    // truncation error (h^2 / 6 times the third derivative) is smaller still.
    const double h = 1e-4;
    int compared = 0;
    for (int n = 0; n < postures; ++n) {
        Eigen::VectorXd q = reference;
        const double s = 0.2 + 0.4 * unit(rng);
        for (const robot::Joint& j : model.joints)
            q[j.iq] = (1 - s) * reference[j.iq] + s * (j.lower + unit(rng) * (j.upper - j.lower));
        q.head<3>() = V(unit(rng), unit(rng), unit(rng));
        q.segment<4>(3) = Eigen::Vector4d(1.0, 0.3 * unit(rng), 0.3 * unit(rng), 0.3 * unit(rng)).normalized();
        robot::forward_kinematics(model, data, q);
        robot::compute_joint_jacobians(model, data);
        const std::vector<PairDistance> active = distances.compute(data);  // a copy: compute() runs again below
        for (const PairDistance& p : active) {
            if (p.distance < 1e-3) continue;
            CollisionDistance::jacobian_row(model, data, p, row);
            for (int k = 0; k < model.nv; ++k) {
                dv.setZero();
                dv[k] = h;
                robot::integrate(model, q, dv, q_plus);
                dv[k] = -h;
                robot::integrate(model, q, dv, q_minus);
                const double fd = (distance_of(distances, model, probe, q_plus, p.pair) -
                                   distance_of(distances, model, probe, q_minus, p.pair)) /
                                  (2 * h);
                EXPECT_NEAR(row[k], fd, 1e-5) << "posture " << n << " pair "
                                              << distances.collision_model().links[std::size_t(p.link_a)].name << " / "
                                              << distances.collision_model().links[std::size_t(p.link_b)].name
                                              << " dof " << k << " distance " << p.distance;
            }
            ++compared;
        }
    }
    return compared;
}

TEST(CollisionDistance, Hrp2RowsMatchFiniteDifferences) {
    const robot::RobotModel model = robot::load_urdf_file(test::source_dir() + "/samples/robots/hrp2.urdf");
    const int compared = compare_rows_with_finite_differences(model, hrp2_half_sitting(model), 4, 11);
    EXPECT_GE(compared, 40);
}

TEST(CollisionDistance, G1RowsMatchFiniteDifferences) {
    MIMIC_REQUIRE_FILE(path, test::data_file("robots/unitree_g1/g1_29dof_rev_1_0.urdf"));
    const robot::RobotModel model = robot::load_urdf_file(path);
    const int compared = compare_rows_with_finite_differences(model, zero_posture(model), 3, 5);
    EXPECT_GE(compared, 30);
}

// The right hand pushed into the front of the chest (as in self_collision_test.cpp): the distance
// says the same as the checker, pair by pair, and the sign agrees with it on random postures.
TEST(CollisionDistance, AgreesWithTheCheckerOnHrp2) {
    const robot::RobotModel model = robot::load_urdf_file(test::source_dir() + "/samples/robots/hrp2.urdf");
    const Eigen::VectorXd half_sitting = hrp2_half_sitting(model);
    SelfCollisionChecker checker(model, half_sitting);
    CollisionDistance distances(checker);
    robot::RobotData data(model);
    robot::forward_kinematics(model, data, half_sitting);
    for (const PairDistance& p : distances.compute(data)) EXPECT_GT(p.distance, 0.0);

    std::mt19937 rng(3);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int overlapping = 0, near = 0;
    for (int n = 0; n < 300; ++n) {
        Eigen::VectorXd q = half_sitting;
        const double s = unit(rng);
        for (const robot::Joint& j : model.joints) q[j.iq] = (1 - s) * q[j.iq] + s * (j.lower + unit(rng) * (j.upper - j.lower));
        robot::forward_kinematics(model, data, q);
        checker.check(data);
        std::vector<double> depth(checker.tested_pairs().size(), -1.0);
        for (const PairDistance& p : distances.compute(data)) {
            const double checker_depth = checker.pair_depth(p.pair);
            ++near;
            if (p.distance < 0) {
                ++overlapping;
                EXPECT_NEAR(-p.distance, checker_depth, 1e-5);  // same depth, any shape kind
            } else if (p.distance > 1e-6) {
                EXPECT_LE(checker_depth, 0.0);
            }
        }
        // Every pair the checker finds in contact is among the active ones.
        int in_contact = 0;
        for (std::size_t k = 0; k < checker.tested_pairs().size(); ++k) in_contact += checker.pair_depth(int(k)) > 1e-6;
        int active_in_contact = 0;
        for (const PairDistance& p : distances.active()) active_in_contact += p.distance < -1e-6;
        EXPECT_EQ(active_in_contact, in_contact);
    }
    EXPECT_GT(overlapping, 50);
    EXPECT_GT(near, overlapping);
}

TEST(CollisionDistance, BadOptionsAndStaleJacobiansThrow) {
    const robot::RobotModel model = robot::load_urdf_file(test::source_dir() + "/samples/robots/hrp2.urdf");
    const SelfCollisionChecker checker(model, hrp2_half_sitting(model));
    EXPECT_THROW(CollisionDistance(checker, CollisionDistanceOptions{0.0}), std::invalid_argument);
    EXPECT_THROW(CollisionDistance(checker, CollisionDistanceOptions{std::nan("")}), std::invalid_argument);
    CollisionDistance distances(checker, CollisionDistanceOptions{1.0});
    robot::RobotData data(model);
    robot::forward_kinematics(model, data, hrp2_half_sitting(model));
    ASSERT_FALSE(distances.compute(data).empty());
    Eigen::RowVectorXd row(model.nv);
    EXPECT_THROW(CollisionDistance::jacobian_row(model, data, distances.active()[0], row), std::logic_error);
    robot::compute_joint_jacobians(model, data);
    Eigen::RowVectorXd short_row(3);
    EXPECT_THROW(CollisionDistance::jacobian_row(model, data, distances.active()[0], short_row), std::invalid_argument);
    // A row of a column-major matrix (inner stride != 1) binds too.
    Eigen::MatrixXd rows(2, model.nv);
    CollisionDistance::jacobian_row(model, data, distances.active()[0], rows.row(1));
    CollisionDistance::jacobian_row(model, data, distances.active()[0], row);
    EXPECT_EQ((rows.row(1) - row).norm(), 0.0);
}

}  // namespace
}  // namespace mimic::collision
