// Multi-body ZMP on the built-in HRP-2-class robot: at rest it is the CoM's ground projection;
// under a pure horizontal acceleration of the whole body it moves back by c_z a / g (the
// cart-table relation, exact for a rigid translation: Kajita et al. 2014, eq. 3.x).
#include <gtest/gtest.h>

#include "src/eval/finite_differences.hpp"
#include "src/balance/multibody_zmp.hpp"
#include "src/retarget/robot_setup.hpp"
#include "src/robot/center_of_mass.hpp"
#include "src/robot/forward_kinematics.hpp"

namespace {

using namespace mimic;

const retarget::RobotSetup& hrp2() {
    static const retarget::RobotSetup s = retarget::load_robot_setup("hrp2", "", "");
    return s;
}

Eigen::Vector3d com_of(const Eigen::VectorXd& q) {
    robot::RobotData d(hrp2().model);
    robot::forward_kinematics(hrp2().model, d, q);
    robot::center_of_mass(hrp2().model, d);
    return d.com;
}

TEST(MultibodyZmp, AtRestIsTheComProjection) {
    const auto& s = hrp2();
    robot::RobotData d(s.model);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(s.model.nv);
    Eigen::Vector2d zmp;
    ASSERT_TRUE(balance::multibody_zmp(s.model, d, s.q_start, zero, zero, zmp));
    const Eigen::Vector3d c = com_of(s.q_start);
    EXPECT_NEAR(zmp.x(), c.x(), 1e-9);
    EXPECT_NEAR(zmp.y(), c.y(), 1e-9);
}

TEST(MultibodyZmp, HorizontalAccelerationShiftsItByComHeightOverG) {
    const auto& s = hrp2();
    robot::RobotData d(s.model);
    const Eigen::VectorXd v = Eigen::VectorXd::Zero(s.model.nv);
    Eigen::VectorXd a = Eigen::VectorXd::Zero(s.model.nv);
    a[0] = 1.0;   // 1 m/s^2 forward
    a[1] = -0.5;  // 0.5 m/s^2 to the right
    Eigen::Vector2d zmp;
    ASSERT_TRUE(balance::multibody_zmp(s.model, d, s.q_start, v, a, zmp));
    const Eigen::Vector3d c = com_of(s.q_start);
    EXPECT_GT(c.z(), 0.5);
    EXPECT_NEAR(zmp.x(), c.x() - c.z() * 1.0 / 9.81, 1e-9);
    EXPECT_NEAR(zmp.y(), c.y() + c.z() * 0.5 / 9.81, 1e-9);
}

TEST(MultibodyZmp, FreeFallHasNoZmp) {
    const auto& s = hrp2();
    robot::RobotData d(s.model);
    const Eigen::VectorXd v = Eigen::VectorXd::Zero(s.model.nv);
    Eigen::VectorXd a = Eigen::VectorXd::Zero(s.model.nv);
    a[2] = -9.81;
    Eigen::Vector2d zmp(7, 7);
    EXPECT_FALSE(balance::multibody_zmp(s.model, d, s.q_start, v, a, zmp));
    EXPECT_EQ(zmp, Eigen::Vector2d(7, 7));
}

TEST(FiniteDifferences, QuadraticJointMotionAndConstantYawRate) {
    const auto& s = hrp2();
    const int frames = 11;
    const double dt = 0.01;
    Eigen::MatrixXd motion(s.model.nq, frames);
    for (int i = 0; i < frames; ++i) {
        const double t = i * dt;
        Eigen::VectorXd q = s.q_start;
        q[7] += 0.3 * t * t;  // first joint: qddot = 0.6, qdot = 0.6 t
        const double yaw = 0.8 * t;
        q[3] = std::cos(yaw / 2), q[4] = 0, q[5] = 0, q[6] = std::sin(yaw / 2);
        motion.col(i) = q;
    }
    Eigen::MatrixXd v, a;
    eval::differentiate_motion(s.model, motion, dt, v, a);
    for (int i = 1; i + 1 < frames; ++i) {
        EXPECT_NEAR(v(6, i), 0.6 * i * dt, 1e-9);
        EXPECT_NEAR(a(6, i), 0.6, 1e-6);
        EXPECT_NEAR(v(5, i), 0.8, 1e-9);  // world angular velocity about z
        EXPECT_NEAR(a(5, i), 0.0, 1e-6);
    }
    EXPECT_NEAR(a(6, 0), 0.6, 1e-6);  // ends repeat the neighbour's acceleration
}

}  // namespace
