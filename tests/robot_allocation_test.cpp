// The per-frame path of src/robot (FK, joint and frame Jacobians, CoM and its Jacobian, RNEA,
// momentum, integrate) allocates nothing once RobotData exists: this file replaces malloc with a
// counting one and runs that path on the Unitree G1.
#include <atomic>
#include <cstdlib>
#include <random>

#include <gtest/gtest.h>

#include "src/robot/center_of_mass.hpp"
#include "src/robot/configuration.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/frame_jacobian.hpp"
#include "src/robot/rnea.hpp"
#include "tests/malloc_counter.hpp"
#include "tests/test_support.hpp"

namespace mimic::robot {
namespace {

TEST(RobotAllocation, PerFramePathAllocatesNothing) {
#if !defined(MIMIC_COUNT_MALLOC)
    GTEST_SKIP() << "malloc is owned by the sanitizer in this build; run the normal build";
#endif
    MIMIC_REQUIRE_FILE(path, test::data_file("robots/unitree_g1/g1_29dof_rev_1_0.urdf"));
    const RobotModel model = load_urdf_file(path);
    RobotData data(model);
    const int nv = model.nv;
    std::vector<int> frames;
    for (const char* name : {"left_ankle_roll_link", "right_ankle_roll_link", "pelvis", "torso_link", "head_link",
                             "left_rubber_hand", "right_rubber_hand"})
        frames.push_back(model.frame_index(name));
    Eigen::MatrixXd stacked(6 * static_cast<int>(frames.size()) + 3, nv);  // as an IK would stack tasks
    Eigen::VectorXd q = neutral_configuration(model);
    Eigen::VectorXd v = Eigen::VectorXd::Zero(nv), a = Eigen::VectorXd::Zero(nv);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    for (int i = 0; i < nv; ++i) {
        v[i] = u(rng);
        a[i] = u(rng);
    }
    const Eigen::VectorXd dq = 0.01 * v;
    double checksum = 0.0;

    const long before = g_allocations.load();
    for (int frame = 0; frame < 100; ++frame) {
        integrate(model, q, dq, q);  // in place; Eigen::Ref binds plain vectors without a copy
        forward_kinematics(model, data, q);
        compute_joint_jacobians(model, data);
        for (std::size_t k = 0; k < frames.size(); ++k)
            frame_jacobian(model, data, frames[k], stacked.middleRows(6 * static_cast<Eigen::Index>(k), 6));
        center_of_mass(model, data);
        com_jacobian(model, data, stacked.bottomRows(3));
        checksum += rnea(model, data, q, v, a).sum();
        momentum(model, data, q, v);
        checksum += data.angular_momentum.norm() + stacked(0, 0);
    }
    const long after = g_allocations.load();
    EXPECT_EQ(after - before, 0) << "allocations on the per-frame path";
    EXPECT_TRUE(std::isfinite(checksum));
    // The counter works: an Eigen VectorXd copy allocates.
    const Eigen::VectorXd copy = q;
    EXPECT_GT(g_allocations.load(), after);
    EXPECT_EQ(copy.size(), model.nq);
}

}  // namespace
}  // namespace mimic::robot
