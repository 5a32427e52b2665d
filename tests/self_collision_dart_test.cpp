// mimic's self-collision checker against DART's collision detection (FCL, primitive shapes) on hrp2,
// whose proxies are the URDF's own boxes and cylinders: both load the same URDF with their own
// loaders, only the pairs mimic tests are enabled in DART, and 1000 random postures are compared.
#include <cstdio>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "src/collision/self_collision.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "tests/test_support.hpp"
#if defined(MIMIC_HAVE_DART)
#include "tests/dart_self_collision.hpp"
#endif

namespace mimic::collision {
namespace {

// A posture uniform within the URDF limits, blended with the reference by a random fraction: fully
// random postures almost all collide (93 % on hrp2), the blend gives both answers in numbers.
Eigen::VectorXd random_posture(const robot::RobotModel& model, const Eigen::VectorXd& reference, std::mt19937& rng) {
    Eigen::VectorXd q = reference;
    const double s = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    for (const robot::Joint& j : model.joints) {
        const double lo = std::isfinite(j.lower) ? j.lower : -std::numbers::pi, hi = std::isfinite(j.upper) ? j.upper : std::numbers::pi;
        const double r = std::uniform_real_distribution<double>(lo, hi)(rng);
        q[j.iq] = reference[j.iq] + s * (r - reference[j.iq]);
    }
    return q;
}

TEST(SelfCollisionDart, Hrp2AgreesWithFclAtRandomPostures) {
#if !defined(MIMIC_HAVE_DART)
    GTEST_SKIP() << "DART (libdart-dev, libdart-utils-urdf-dev) not found at configure time";
#else
    const std::string path = test::source_dir() + "/samples/robots/hrp2.urdf";
    const robot::RobotModel model = robot::load_urdf_file(path);
    Eigen::VectorXd reference = Eigen::VectorXd::Zero(model.nq);
    reference[3] = 1.0;
    // The half-sitting posture's arms and legs (samples/robots/hrp2.half_sitting.json).
    for (const auto& [joint, value] : std::vector<std::pair<const char*, double>>{
             {"RLEG_JOINT2", -0.453785606}, {"RLEG_JOINT3", 0.872664626}, {"RLEG_JOINT4", -0.41887902},
             {"LLEG_JOINT2", -0.453785606}, {"LLEG_JOINT3", 0.872664626}, {"LLEG_JOINT4", -0.41887902},
             {"CHEST_JOINT1", 0.034906585}, {"RARM_JOINT0", 0.261799388}, {"RARM_JOINT1", -0.174532925},
             {"RARM_JOINT3", -0.523598776}, {"LARM_JOINT0", 0.261799388}, {"LARM_JOINT1", 0.174532925},
             {"LARM_JOINT3", -0.523598776}})
        reference[model.joints[static_cast<std::size_t>(model.joint_index(joint))].iq] = value;
    SelfCollisionChecker checker(model, reference);
    robot::RobotData data(model);
    test::DartSelfCollision dart(path, model, checker.tested_pair_names());

    // Agreement is required except where either side's deepest penetration is below 1 mm: FCL's
    // GJK/EPA (libccd) and mimic's EPA stop at different tolerances, and a pair grazing at 0.1 mm is
    // a tie for a self-collision metric.
    constexpr double kMargin = 1e-3;
    std::mt19937 rng(2026);
    int both = 0, neither = 0, within_margin = 0, disagree = 0, pair_mismatch = 0;
    double worst_depth_gap = 0.0, depth_gap_sum = 0.0;
    for (int trial = 0; trial < 1000; ++trial) {
        const Eigen::VectorXd q = random_posture(model, reference, rng);
        robot::forward_kinematics(model, data, q);
        const SelfCollisionResult& ours = checker.check(data);
        const test::DartSelfCollision::Answer theirs = dart.answer(q);
        if (ours.colliding == theirs.colliding) {
            (ours.colliding ? both : neither) += 1;
            if (ours.colliding) {
                depth_gap_sum += std::abs(ours.max_depth_m - theirs.max_depth_m);
                // The deepest pair mimic reports is among the pairs FCL finds in contact.
                std::pair<std::string, std::string> p(ours.link_a, ours.link_b);
                if (p.second < p.first) std::swap(p.first, p.second);
                if (ours.max_depth_m > kMargin && !theirs.pairs.count(p)) ++pair_mismatch;
            }
            continue;
        }
        const double depth = std::max(ours.max_depth_m, theirs.max_depth_m);
        if (depth < kMargin) {
            ++within_margin;
        } else {
            ++disagree;
            worst_depth_gap = std::max(worst_depth_gap, depth);
            ADD_FAILURE() << "trial " << trial << ": mimic " << ours.colliding << " (" << ours.max_depth_m << " m, "
                          << ours.link_a << " " << ours.link_b << "), DART " << theirs.colliding << " ("
                          << theirs.max_depth_m << " m)";
        }
    }
    std::printf("hrp2, 1000 random postures: both colliding %d, both free %d, differ within 1 mm %d, differ %d, "
                "deepest pair not in FCL's contacts %d; mean |deepest depth mimic - FCL| when both collide %.2e m\n",
                both, neither, within_margin, disagree, pair_mismatch, both ? depth_gap_sum / both : 0.0);
    RecordProperty("both_colliding", both);
    RecordProperty("both_free", neither);
    RecordProperty("differ_within_margin", within_margin);
    EXPECT_EQ(disagree, 0) << "worst " << worst_depth_gap;
    // FCL lists contact points, not the shortest separating translation: where two pairs are nearly
    // equally deep, the one we rank deepest can be missing from its list. Measured 1 of 1000 (0
    // before hrp2's head proxy became a sphere).
    EXPECT_LE(pair_mismatch, 5);
    // The sample exercises both answers.
    EXPECT_GT(both, 100);
    EXPECT_GT(neither, 100);
#endif
}

}  // namespace
}  // namespace mimic::collision
