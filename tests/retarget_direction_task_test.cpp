// DirectionTask (src/retarget/direction_task.hpp): the chest direction task alone on the built-in
// HRP-2 (free base), started 150 degrees away from its target. The angle error turns the chest onto
// the target; the thesis's cross-product error (ik::OrientationVectorTask) turns it the other way,
// to the antipode, where its error vanishes: the half-turn of the G1 trunk on cmu_02_05.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "src/ik/prioritized_solver.hpp"
#include "src/retarget/direction_task.hpp"
#include "src/retarget/robot_setup.hpp"
#include "src/robot/configuration.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/frame_jacobian.hpp"

namespace mimic::retarget {
namespace {

constexpr double kPi = std::numbers::pi;

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / kPi;
}

// Chest direction after `iterations` gain-1 steps of the task alone, from half-sitting.
double final_angle_deg(ik::Task& task, const RobotSetup& s, const Eigen::Vector3d& target, int iterations) {
    robot::RobotData data(s.model);
    ik::PrioritizedProblem problem(s.model.nv, 3, 1);
    ik::PrioritizedSolver solver(s.model.nv, 3, 1, ik::SolverSettings{0.005, 0.002});
    Eigen::VectorXd q = s.q_start;
    for (int k = 0; k < iterations; ++k) {
        robot::forward_kinematics(s.model, data, q);
        robot::compute_joint_jacobians(s.model, data);
        problem.clear();
        problem.add_level(3);
        task.fill(s.model, data, q, problem, 0);
        solver.solve(problem);
        // At most 0.2 rad per step, as a trust region would: the path, not one leap, is tested.
        const double scale = std::min(1.0, 0.2 / std::max(1e-12, solver.step().cwiseAbs().maxCoeff()));
        robot::integrate(s.model, q, solver.step() * scale, q);
    }
    robot::forward_kinematics(s.model, data, q);
    return angle_deg(data.oMf[std::size_t(s.chest_frame)].R * s.map.chest.forward, target);
}

TEST(DirectionTask, ErrorIsTheAngleAboutTheShortestAxis) {
    const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
    const Eigen::Vector3d t(std::cos(2.9), std::sin(2.9), 0.0);  // 166 deg from x about +z
    const Eigen::Vector3d e = direction_error(x, t);
    EXPECT_NEAR(e.norm(), 2.9, 1e-12);  // the angle, where |t x x| = sin(2.9) = 0.24
    EXPECT_NEAR(e.z(), 2.9, 1e-12);
    // Opposite vectors: a half turn about the vertical.
    const Eigen::Vector3d opposite = direction_error(x, -x);
    EXPECT_NEAR(opposite.z(), kPi, 1e-12);
    EXPECT_NEAR(opposite.head<2>().norm(), 0.0, 1e-12);
    EXPECT_NEAR(direction_error(x, x).norm(), 0.0, 1e-15);
}

TEST(DirectionTask, TurnsTheChestOntoATarget150DegreesAway) {
    const RobotSetup s = load_robot_setup("hrp2", "", "");
    robot::RobotData data(s.model);
    robot::forward_kinematics(s.model, data, s.q_start);
    const Eigen::Vector3d start = data.oMf[std::size_t(s.chest_frame)].R * s.map.chest.forward;
    const double a = 150.0 * kPi / 180.0;
    const Eigen::Vector3d target = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) * start;
    ASSERT_NEAR(angle_deg(start, target), 150.0, 0.5);  // the chest leans a little at half-sitting

    DirectionTask angle(s.model, s.chest_frame, s.map.chest.forward, target);
    EXPECT_LT(final_angle_deg(angle, s, target, 30), 0.01);
    // The cross-product task gets there too since its error past 90 deg is 2 - sin(theta) instead
    // of sin(theta) (src/ik/tasks.hpp); with sin(theta) it ended at 180 deg, error zero.
    ik::OrientationVectorTask cross(s.model, s.chest_frame, s.map.chest.forward, target);
    EXPECT_LT(final_angle_deg(cross, s, target, 30), 0.01);
}

}  // namespace
}  // namespace mimic::retarget
