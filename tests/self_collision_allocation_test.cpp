// SelfCollisionChecker::check allocates nothing once the checker exists: this file replaces malloc
// with a counting one (as robot_allocation_test.cpp does) and checks G1 and hrp2 postures, colliding
// and free, so every narrow-phase path (closed forms, GJK/EPA, the result's link names) runs.
#include <atomic>
#include <cstdlib>
#include <random>

#include <gtest/gtest.h>

#include "src/collision/collision_distance.hpp"
#include "src/collision/self_collision.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/frame_jacobian.hpp"
#include "tests/malloc_counter.hpp"
#include "tests/test_support.hpp"

namespace mimic::collision {
namespace {

void expect_no_allocation(const std::string& path) {
    const robot::RobotModel model = robot::load_urdf_file(path);
    Eigen::VectorXd reference = Eigen::VectorXd::Zero(model.nq);
    reference[3] = 1.0;
    SelfCollisionChecker checker(model, reference);
    robot::RobotData data(model);
    std::vector<Eigen::VectorXd> postures;
    std::mt19937 rng(4);
    for (int i = 0; i < 200; ++i) {
        // Random within the limits, blended with the reference so that some postures are free.
        Eigen::VectorXd q = reference;
        const double s = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
        for (const robot::Joint& j : model.joints)
            q[j.iq] = s * std::uniform_real_distribution<double>(std::max(j.lower, -3.0), std::min(j.upper, 3.0))(rng);
        postures.push_back(q);
    }
    int colliding = 0, free = 0;
    const long before = g_allocations.load();
    for (const Eigen::VectorXd& q : postures) {
        robot::forward_kinematics(model, data, q);
        (checker.check(data).colliding ? colliding : free) += 1;
    }
    const long after = g_allocations.load();
    EXPECT_EQ(after - before, 0) << path;

    // The distance rows too: every active pair's distance and Jacobian row (closed forms, GJK on the
    // cores, EPA on overlapping pairs), with the activation wide enough that every path runs.
    CollisionDistance distances(checker, CollisionDistanceOptions{0.1});
    Eigen::MatrixXd rows(static_cast<Eigen::Index>(checker.tested_pairs().size()), model.nv);
    std::size_t rows_filled = 0;
    const long before_rows = g_allocations.load();
    for (const Eigen::VectorXd& q : postures) {
        robot::forward_kinematics(model, data, q);
        robot::compute_joint_jacobians(model, data);
        Eigen::Index k = 0;
        for (const PairDistance& p : distances.compute(data)) CollisionDistance::jacobian_row(model, data, p, rows.row(k++));
        rows_filled += static_cast<std::size_t>(k);
    }
    EXPECT_EQ(g_allocations.load() - before_rows, 0) << path;
    EXPECT_GT(rows_filled, postures.size());
    EXPECT_GT(colliding, 10) << path;
    EXPECT_GT(free, 0) << path;
}

TEST(SelfCollisionAllocation, CheckAllocatesNothing) {
#if !defined(MIMIC_COUNT_MALLOC)
    GTEST_SKIP() << "malloc is owned by the sanitizer in this build; run the normal build";
#endif
    expect_no_allocation(test::source_dir() + "/samples/robots/hrp2.urdf");
    MIMIC_REQUIRE_FILE(g1, test::data_file("robots/unitree_g1/g1_29dof_rev_1_0.urdf"));
    expect_no_allocation(g1);
}

}  // namespace
}  // namespace mimic::collision
