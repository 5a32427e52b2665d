// OrientationVectorTask past 90 deg (src/ik/tasks.cpp): the error V_t x V of the thesis's
// orientation-vector task has the size sin(theta), which falls again past 90 deg and vanishes at
// V = -V_t, so Gauss-Newton steps on it turned V away from its target and held it there, error
// zero, pointing the opposite way: the character validation's proportioned Boxing_Toes head turned
// half a turn (head normal RMS 1.81, docs/validate-character.md). Past 90 deg the error's size is
// now 2 - sin(theta), rising to 2 at 180 deg; below 90 deg it is unchanged.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "src/eval/tracking_error.hpp"
#include "src/ik/prioritized_solver.hpp"
#include "src/ik/tasks.hpp"
#include "src/retarget/robot_setup.hpp"
#include "src/robot/configuration.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/frame_jacobian.hpp"
#include "src/robot/robot_data.hpp"

namespace {

using namespace mimic;

constexpr double kDeg = std::numbers::pi / 180.0;

void update(const robot::RobotModel& model, robot::RobotData& data, const Eigen::VectorXd& q) {
    robot::forward_kinematics(model, data, q);
    robot::compute_joint_jacobians(model, data);
}

struct Hrp2Chest {
    retarget::RobotSetup setup = retarget::load_robot_setup("hrp2", "", "");
    const robot::RobotModel& model = setup.model;
    int chest = model.frame_index(setup.map.chest.link);
    Eigen::VectorXd q = setup.q_start;
    // The chest's forward axis now, in the world.
    Eigen::Vector3d forward() {
        robot::RobotData data(model);
        update(model, data, q);
        return data.oMf[std::size_t(chest)].R * Eigen::Vector3d::UnitX();
    }
};

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

// From every start, 90 to 180 deg away, repeated solver steps on the task alone bring the chest's
// forward axis onto the target; before, from 120 deg on they ended at 180 deg with zero error.
TEST(OrientationVectorTask, PastNinetyDegreesStepsTurnTheAxisTowardsTheTarget) {
    for (const double start_deg : {100.0, 120.0, 150.0, 170.0, 179.0, 180.0}) {
        Hrp2Chest h;
        const Eigen::Vector3d v0 = h.forward();
        const Eigen::Vector3d across = v0.cross(Eigen::Vector3d::UnitZ()).normalized();
        const Eigen::Vector3d target = Eigen::AngleAxisd(start_deg * kDeg, across) * v0;
        ik::OrientationVectorTask task(h.model, h.chest, Eigen::Vector3d::UnitX(), target);
        ik::PrioritizedProblem problem(h.model.nv, 8, 1);
        ik::PrioritizedSolver solver(h.model.nv, 8, 1);
        const int level = problem.add_level(3);
        robot::RobotData data(h.model);
        double first_error = 0.0;
        for (int step = 0; step < 40; ++step) {
            update(h.model, data, h.q);
            task.fill(h.model, data, h.q, problem, level);
            if (step == 0) first_error = problem.target(level).norm();
            solver.solve(problem);
            robot::integrate(h.model, h.q, solver.step(), h.q);
        }
        const double left_deg = angle_between(h.forward(), target) / kDeg;
        EXPECT_LT(left_deg, 1e-3) << "from " << start_deg << " deg";
        // The error's size 2 - sin(theta) at the start: largest (2) at 180 deg.
        EXPECT_NEAR(first_error, 2.0 - std::sin(start_deg * kDeg), 1e-9) << start_deg;
    }
}

// The error and its Jacobian are continuous at 90 deg and J = -de/dv past it (central differences),
// also within a hair of 180 deg.
TEST(OrientationVectorTask, ErrorAndJacobianAreContinuousAtNinetyAndExactPastIt) {
    Hrp2Chest h;
    const Eigen::Vector3d v0 = h.forward();
    auto task_at = [&](double deg, const Eigen::Vector3d& axis) {
        return ik::OrientationVectorTask(h.model, h.chest, Eigen::Vector3d::UnitX(),
                                         Eigen::AngleAxisd(deg * kDeg, axis) * v0);
    };
    robot::RobotData data(h.model);
    update(h.model, data, h.q);
    Eigen::MatrixXd j_below(3, h.model.nv), j_above(3, h.model.nv);
    Eigen::VectorXd e_below(3), e_above(3);
    const Eigen::Vector3d tilt = v0.cross(Eigen::Vector3d(0.3, 0.2, 1.0)).normalized();  // across v0: the angle is deg
    task_at(90.0 - 1e-7, tilt).compute(h.model, data, h.q, j_below, e_below);
    task_at(90.0 + 1e-7, tilt).compute(h.model, data, h.q, j_above, e_above);
    EXPECT_LT((e_below - e_above).norm(), 1e-8);
    EXPECT_LT((j_below - j_above).cwiseAbs().maxCoeff(), 1e-6);

    for (const double deg : {95.0, 135.0, 175.0, 179.9}) {
        ik::OrientationVectorTask task = task_at(deg, tilt);
        Eigen::MatrixXd jac(3, h.model.nv);
        Eigen::VectorXd e(3), ep(3), em(3);
        update(h.model, data, h.q);
        task.compute(h.model, data, h.q, jac, e);
        const double step = 1e-7;
        double worst = 0.0, scale = 0.0;
        Eigen::MatrixXd unused(3, h.model.nv);
        Eigen::VectorXd qp(h.model.nq), qm(h.model.nq);
        for (int k = 0; k < h.model.nv; ++k) {
            Eigen::VectorXd dv = Eigen::VectorXd::Zero(h.model.nv);
            dv[k] = step;
            robot::integrate(h.model, h.q, dv, qp);
            robot::integrate(h.model, h.q, -dv, qm);
            update(h.model, data, qp);
            task.compute(h.model, data, qp, unused, ep);
            update(h.model, data, qm);
            task.compute(h.model, data, qm, unused, em);
            const Eigen::Vector3d fd = -(ep - em) / (2.0 * step);
            worst = std::max(worst, (jac.col(k) - fd).cwiseAbs().maxCoeff());
            scale = std::max(scale, fd.cwiseAbs().maxCoeff());
        }
        EXPECT_LT(worst, 1e-5 * std::max(1.0, scale)) << deg << " deg";
    }
}

}  // namespace

// The direction metric's parts add up (eval::direction_parts): yaw^2 + pitch^2 = angle^2 on every
// pair of vectors, so an RMS part can never exceed the RMS total (issue 15's metric consistency:
// the old yaw-angle difference gave a head yaw part of 36.37 deg under a total of 36.05).

TEST(DirectionParts, YawAndPitchAddUpToTheAngle) {
    std::srand(7);
    auto unit = [] {
        Eigen::Vector3d v = Eigen::Vector3d::Random();
        return Eigen::Vector3d(v.normalized());
    };
    mimic::eval::DirectionRms rms;
    for (int i = 0; i < 2000; ++i) {
        const Eigen::Vector3d t = unit(), v = unit();
        const auto p = mimic::eval::direction_parts(t, v);
        EXPECT_NEAR(p.yaw * p.yaw + p.pitch * p.pitch, p.angle * p.angle, 1e-12);
        EXPECT_NEAR(p.angle, std::acos(std::clamp(t.dot(v), -1.0, 1.0)), 1e-9);
        rms.add(t, v);
    }
    // Near vertical: the robot looks 1 deg from straight down, the target 1 deg the other way.
    const double d = std::numbers::pi / 180.0;
    const Eigen::Vector3d down_a(std::sin(d), 0, -std::cos(d)), down_b(-std::sin(d), 0, -std::cos(d));
    const auto near = mimic::eval::direction_parts(down_b, down_a);
    EXPECT_NEAR(near.angle, 2 * d, 1e-12);
    EXPECT_LE(std::abs(near.yaw), near.angle + 1e-12);  // the old yaw difference said 180 deg
    EXPECT_LE(rms.yaw_deg.rms(), rms.angle_deg.rms());
    EXPECT_LE(rms.pitch_deg.rms(), rms.angle_deg.rms());
    // A target lower than the robot's vector is a positive pitch (x forward, z up).
    const auto lower = mimic::eval::direction_parts(Eigen::Vector3d(1, 0, -0.1).normalized(), Eigen::Vector3d::UnitX());
    EXPECT_GT(lower.pitch, 0.0);
    EXPECT_NEAR(lower.yaw, 0.0, 1e-12);
    // A heading compares the horizontal directions only.
    const auto heading = mimic::eval::direction_parts(Eigen::Vector3d(1, 1, 0.8), Eigen::Vector3d(1, 0, -0.5), true);
    EXPECT_NEAR(heading.angle, std::numbers::pi / 4, 1e-12);
    EXPECT_NEAR(heading.yaw, std::numbers::pi / 4, 1e-12);
    EXPECT_EQ(heading.pitch, 0.0);
}
