// IK tasks on the Unitree G1 URDF: every task Jacobian equals the central finite difference of
// the task error along each velocity coordinate (J = -de/dv), axis selection keeps the right rows,
// and one solver step on tasks built from them removes the expected fraction of the errors.
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "src/ik/prioritized_solver.hpp"
#include "src/ik/tasks.hpp"
#include "src/robot/center_of_mass.hpp"
#include "src/robot/configuration.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/frame_jacobian.hpp"
#include "src/robot/robot_data.hpp"
#include "src/robot/robot_model.hpp"
#include "tests/malloc_counter.hpp"
#include "tests/ik_task_kinematics.hpp"
#include "tests/test_support.hpp"

namespace mimic::ik {
namespace {

using robot::RobotData;
using robot::RobotModel;

Eigen::VectorXd random_configuration(const RobotModel& model, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> unit(0.0, 1.0), sym(-1.0, 1.0);
    Eigen::VectorXd q(model.nq);
    q.head<3>() = Eigen::Vector3d(sym(rng), sym(rng), 0.8 + 0.1 * sym(rng));
    Eigen::Vector4d quat(sym(rng), sym(rng), sym(rng), sym(rng));
    q.segment<4>(3) = quat.normalized();
    for (const robot::Joint& j : model.joints) {
        const double lo = std::isfinite(j.lower) ? j.lower : -std::numbers::pi;
        const double hi = std::isfinite(j.upper) ? j.upper : std::numbers::pi;
        q[j.iq] = lo + (0.05 + 0.9 * unit(rng)) * (hi - lo);
    }
    return q;
}

Eigen::Matrix3d random_rotation(std::mt19937_64& rng, double max_angle) {
    std::uniform_real_distribution<double> sym(-1.0, 1.0);
    const Eigen::Vector3d axis = Eigen::Vector3d(sym(rng), sym(rng), sym(rng)).normalized();
    return Eigen::AngleAxisd(max_angle * std::abs(sym(rng)), axis).toRotationMatrix();
}

// Largest |J - (-de/dv)| over all entries, central differences with step h on each coordinate.
double jacobian_gap(Task& task, const RobotModel& model, RobotData& data, const Eigen::VectorXd& q) {
    const int m = task.dimension();
    Eigen::MatrixXd jac(m, model.nv), unused(m, model.nv);
    Eigen::VectorXd e(m), e_plus(m), e_minus(m);
    test::update_task_kinematics(model, data, q);
    task.compute(model, data, q, jac, e);
    const double h = 1e-6;
    Eigen::VectorXd qp(model.nq), qm(model.nq), dv = Eigen::VectorXd::Zero(model.nv);
    double worst = 0.0;
    for (int k = 0; k < model.nv; ++k) {
        dv.setZero();
        dv[k] = h;
        robot::integrate(model, q, dv, qp);
        robot::integrate(model, q, -dv, qm);
        test::update_task_kinematics(model, data, qp);
        task.compute(model, data, qp, unused, e_plus);
        test::update_task_kinematics(model, data, qm);
        task.compute(model, data, qm, unused, e_minus);
        const Eigen::VectorXd fd = -(e_plus - e_minus) / (2.0 * h);
        worst = std::max(worst, (jac.col(k) - fd).cwiseAbs().maxCoeff());
    }
    test::update_task_kinematics(model, data, q);
    return worst;
}

class G1Tasks : public ::testing::Test {
protected:
    void SetUp() override {
        const std::string path = test::data_file("robots/unitree_g1/g1_29dof_rev_1_0.urdf");
        if (path.empty() || !std::ifstream(path).good()) GTEST_SKIP() << "test data missing: " << path;
        model_ = robot::load_urdf_file(path);
    }
    RobotModel model_;
};

TEST_F(G1Tasks, JacobiansMatchFiniteDifferencesOfTheErrors) {
    RobotData data(model_);
    std::mt19937_64 rng(29);
    std::uniform_real_distribution<double> sym(-1.0, 1.0);
    const int lfoot = model_.frame_index("left_ankle_roll_link");
    const int lhand = model_.frame_index("left_rubber_hand");
    const int torso = model_.frame_index("torso_link");
    const int pelvis = model_.frame_index("pelvis");
    ASSERT_EQ(model_.nv, 35);
    double worst[7] = {0, 0, 0, 0, 0, 0, 0};
    for (int trial = 0; trial < 5; ++trial) {
        const Eigen::VectorXd q = random_configuration(model_, rng);
        test::update_task_kinematics(model_, data, q);
        // Targets near but not at the current values, so errors and their derivatives are generic.
        robot::SE3 foot_target = data.oMf[lfoot];
        foot_target.R = random_rotation(rng, 2.5) * foot_target.R;
        foot_target.p += Eigen::Vector3d(sym(rng), sym(rng), sym(rng)) * 0.2;
        PoseTask pose(model_, lfoot, foot_target);
        PositionTask hand(model_, lhand, data.oMf[lhand].p + Eigen::Vector3d(0.1, -0.05, 0.2));
        OrientationVectorTask chest(model_, torso, Eigen::Vector3d::UnitX(),
                                    Eigen::Vector3d(sym(rng), sym(rng), sym(rng)).normalized());
        OrientationVectorTask chest2(model_, torso, Eigen::Vector3d::UnitX(), chest.target,
                                     OrientationVectorRows::target_plane);
        ComGroundTask com(model_, Eigen::Vector2d(sym(rng), sym(rng)) * 0.1);
        Eigen::VectorXd posture_target(model_.num_joints());
        for (int j = 0; j < model_.num_joints(); ++j) posture_target[j] = 0.3 * sym(rng);
        PostureTask posture(model_, posture_target);
        PoseTask waist_selected(model_, pelvis, data.oMf[pelvis]);
        waist_selected.target.R = random_rotation(rng, 1.0) * waist_selected.target.R;
        waist_selected.rows = 0b101100;  // rows 2, 3, 5 of [x y z rx ry rz]: z, rx, rz

        Task* tasks[7] = {&pose, &hand, &chest, &com, &posture, &waist_selected, &chest2};
        for (int t = 0; t < 7; ++t) worst[t] = std::max(worst[t], jacobian_gap(*tasks[t], model_, data, q));
    }
    const char* names[7] = {"pose", "position", "orientation vector", "CoM ground", "posture", "pose rows 2,3,5",
                            "orientation, 2 rows"};
    for (int t = 0; t < 7; ++t) {
        EXPECT_LE(worst[t], 1e-6) << names[t];
        std::printf("%-20s max |J + de/dv| = %.3g\n", names[t], worst[t]);
    }
}

TEST_F(G1Tasks, AxisSelectionKeepsTheChosenRowsInOrder) {
    RobotData data(model_);
    std::mt19937_64 rng(3);
    const Eigen::VectorXd q = random_configuration(model_, rng);
    test::update_task_kinematics(model_, data, q);
    const int hand = model_.frame_index("right_rubber_hand");
    robot::SE3 target = data.oMf[hand];
    target.p += Eigen::Vector3d(0.1, 0.2, 0.3);
    target.R = random_rotation(rng, 0.5) * target.R;
    PoseTask all(model_, hand, target), some(model_, hand, target);
    some.rows = 0b100101;  // x, z, rz
    ASSERT_EQ(some.dimension(), 3);
    Eigen::MatrixXd ja(6, model_.nv), js(3, model_.nv);
    Eigen::VectorXd ea(6), es(3);
    all.compute(model_, data, q, ja, ea);
    some.compute(model_, data, q, js, es);
    EXPECT_EQ(es[0], ea[0]);
    EXPECT_EQ(es[1], ea[2]);
    EXPECT_EQ(es[2], ea[5]);
    EXPECT_NEAR(ea[0], 0.1, 1e-12);
    EXPECT_NEAR(ea[2], 0.3, 1e-12);
    EXPECT_TRUE(js.row(2).isApprox(ja.row(5)));
}

// Tasks -> problem -> solver -> integrate, repeated: feet held, CoM moved 2 cm forward, the left
// hand moved 5 cm. At gain 1 each step is a Gauss-Newton step of the stack, so the errors fall
// quadratically; after six steps all three are at rounding level.
TEST_F(G1Tasks, RepeatedSolverStepsOnTasksConvergeToTheTargets) {
    RobotData data(model_);
    Eigen::VectorXd q = robot::neutral_configuration(model_);
    q[2] = 0.75;
    for (const char* side : {"left", "right"}) {  // bent knees: away from the straight-leg singularity
        q[model_.joints[model_.joint_index(std::string(side) + "_hip_pitch_joint")].iq] = -0.3;
        q[model_.joints[model_.joint_index(std::string(side) + "_knee_joint")].iq] = 0.6;
        q[model_.joints[model_.joint_index(std::string(side) + "_ankle_pitch_joint")].iq] = -0.3;
    }
    test::update_task_kinematics(model_, data, q);
    const int lfoot = model_.frame_index("left_ankle_roll_link");
    const int rfoot = model_.frame_index("right_ankle_roll_link");
    const int hand = model_.frame_index("left_rubber_hand");
    PoseTask left(model_, lfoot, data.oMf[lfoot]), right(model_, rfoot, data.oMf[rfoot]);
    ComGroundTask com(model_, data.com.head<2>() + Eigen::Vector2d(0.02, 0.0));
    PositionTask reach(model_, hand, data.oMf[hand].p + Eigen::Vector3d(0.05, 0.0, 0.05));
    PrioritizedProblem problem(model_.nv, 32, 4);
    PrioritizedSolver solver(model_.nv, 32, 4);
    const int feet = problem.add_level(12);
    const int com_level = problem.add_level(2);
    const int hand_level = problem.add_level(3);
    double errors[3] = {0, 0, 0};
    for (int step = 0; step < 6; ++step) {
        test::update_task_kinematics(model_, data, q);
        left.fill(model_, data, q, problem, feet, 0);
        right.fill(model_, data, q, problem, feet, 6);
        com.fill(model_, data, q, problem, com_level);
        reach.fill(model_, data, q, problem, hand_level);
        for (int l = 0; l < 3; ++l) errors[l] = problem.target(l).norm();
        std::printf("step %d: feet %.3g, CoM %.3g, hand %.3g\n", step, errors[0], errors[1], errors[2]);
        solver.solve(problem);
        ASSERT_EQ(solver.report().status, SolveStatus::converged);
        EXPECT_LE(solver.residual_norm(0), 1e-12);  // each linearised level met exactly
        EXPECT_LE(solver.residual_norm(1), 1e-12);
        EXPECT_LE(solver.residual_norm(2), 1e-9);
        robot::integrate(model_, q, solver.step(), q);
    }
    EXPECT_LE(errors[0], 1e-9);
    EXPECT_LE(errors[1], 1e-9);
    EXPECT_LE(errors[2], 1e-9);
}

TEST_F(G1Tasks, FillingALevelAllocatesNothing) {
#if !defined(MIMIC_COUNT_MALLOC)
    GTEST_SKIP() << "malloc is owned by the sanitizer in this build; run the normal build";
#else
    RobotData data(model_);
    std::mt19937_64 rng(4);
    const Eigen::VectorXd q = random_configuration(model_, rng);
    const int foot = model_.frame_index("left_ankle_roll_link");
    const int torso = model_.frame_index("torso_link");
    PoseTask pose(model_, foot);
    OrientationVectorTask chest(model_, torso, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX());
    ComGroundTask com(model_);
    PostureTask posture(model_, Eigen::VectorXd::Zero(model_.num_joints()));
    PrioritizedProblem problem(model_.nv, 64, 4);
    PrioritizedSolver solver(model_.nv, 64, 4);
    const long before = g_allocations.load();
    for (int frame = 0; frame < 10; ++frame) {
        test::update_task_kinematics(model_, data, q);
        problem.clear();
        pose.fill(model_, data, q, problem, problem.add_level(6));
        com.fill(model_, data, q, problem, problem.add_level(2));
        chest.fill(model_, data, q, problem, problem.add_level(3));
        posture.fill(model_, data, q, problem, problem.add_level(model_.num_joints()));
        solver.solve(problem);
    }
    EXPECT_EQ(g_allocations.load() - before, 0);
    const long check = g_allocations.load();
    PostureTask another(model_, Eigen::VectorXd::Zero(model_.num_joints()));  // the counter works
    EXPECT_GT(g_allocations.load(), check);
#endif
}

}  // namespace
}  // namespace mimic::ik
