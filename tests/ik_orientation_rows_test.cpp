// The two-row form of the orientation-vector task (OrientationVectorRows::target_plane) against
// the three world rows, in the thesis's 8-level stack on the Unitree G1 URDF: the same solver step
// and the same level residuals (the rows span the same least-squares problem), with fewer rank-
// deficient (damped) levels. Its Jacobian against finite differences is in ik_tasks_test.cpp.
#include <cmath>
#include <fstream>
#include <memory>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "src/ik/prioritized_solver.hpp"
#include "src/ik/tasks.hpp"
#include "src/robot/center_of_mass.hpp"
#include "src/robot/configuration.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/frame_jacobian.hpp"
#include "src/robot/robot_data.hpp"
#include "src/robot/robot_model.hpp"
#include "tests/ik_task_kinematics.hpp"
#include "tests/test_support.hpp"

namespace mimic::ik {
namespace {

using robot::RobotData;
using robot::RobotModel;

TEST(OrientationVectorRows, PlaneBasisIsOrthonormalAndOrthogonalToTheVector) {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> g(0.0, 1.0);
    double worst = 0.0;
    for (int t = 0; t < 1000; ++t) {
        Eigen::Vector3d v(g(rng), g(rng), g(rng));
        if (t < 3) v = Eigen::Vector3d::Unit(t) * 2.0;  // the axes themselves
        const Eigen::Matrix<double, 2, 3> b = OrientationVectorTask::plane_basis(v);
        worst = std::max(worst, (b * b.transpose() - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff());
        worst = std::max(worst, (b * v.normalized()).cwiseAbs().maxCoeff());
        worst = std::max(worst, (Eigen::Vector3d(b.row(0).cross(b.row(1))) - v.normalized()).norm());
    }
    EXPECT_LE(worst, 1e-15);
    const Eigen::Matrix<double, 2, 3> zero = OrientationVectorTask::plane_basis(Eigen::Vector3d::Zero());
    EXPECT_TRUE(zero.allFinite());
}

struct ThesisStack {
    ThesisStack(const RobotModel& m, OrientationVectorRows form) {
        const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
        lfoot = std::make_unique<PoseTask>(m, m.frame_index("left_ankle_roll_link"));
        rfoot = std::make_unique<PoseTask>(m, m.frame_index("right_ankle_roll_link"));
        com = std::make_unique<ComGroundTask>(m);
        head = std::make_unique<PositionTask>(m, m.frame_index("head_link"));
        lwrist = std::make_unique<PoseTask>(m, m.frame_index("left_rubber_hand"));
        rwrist = std::make_unique<PoseTask>(m, m.frame_index("right_rubber_hand"));
        chest = std::make_unique<OrientationVectorTask>(m, m.frame_index("torso_link"), x, x, form);
        waist = std::make_unique<OrientationVectorTask>(m, m.frame_index("pelvis"), x, x, form);
        head_dir = std::make_unique<OrientationVectorTask>(m, m.frame_index("head_link"), x, x, form);
    }
    // Targets: the features at q_target (feet where they are at q).
    void set_targets(const RobotModel& m, RobotData& d, const Eigen::VectorXd& q, const Eigen::VectorXd& q_target) {
        test::update_task_kinematics(m, d, q);
        lfoot->target = d.oMf[std::size_t(lfoot->frame)];
        rfoot->target = d.oMf[std::size_t(rfoot->frame)];
        test::update_task_kinematics(m, d, q_target);
        com->target = d.com.head<2>();
        head->target = d.oMf[std::size_t(head->frame)].p;
        lwrist->target = d.oMf[std::size_t(lwrist->frame)];
        rwrist->target = d.oMf[std::size_t(rwrist->frame)];
        for (OrientationVectorTask* t : {chest.get(), waist.get(), head_dir.get()})
            t->target = d.oMf[std::size_t(t->frame)].R * t->axis;
    }
    void fill(const RobotModel& m, const RobotData& d, const Eigen::VectorXd& q, PrioritizedProblem& p) {
        p.clear();
        const int feet = p.add_level(12);
        lfoot->fill(m, d, q, p, feet, 0);
        rfoot->fill(m, d, q, p, feet, 6);
        com->fill(m, d, q, p, p.add_level(2));
        head->fill(m, d, q, p, p.add_level(3));
        lwrist->fill(m, d, q, p, p.add_level(6));
        rwrist->fill(m, d, q, p, p.add_level(6));
        for (OrientationVectorTask* t : {chest.get(), waist.get(), head_dir.get()})
            t->fill(m, d, q, p, p.add_level(t->dimension()));
    }
    std::unique_ptr<PoseTask> lfoot, rfoot, lwrist, rwrist;
    std::unique_ptr<ComGroundTask> com;
    std::unique_ptr<PositionTask> head;
    std::unique_ptr<OrientationVectorTask> chest, waist, head_dir;
};

TEST(OrientationVectorRows, TwoRowsGiveTheSameStepsAsThreeInTheThesisStack) {
    const std::string path = test::data_file("robots/unitree_g1/g1_29dof_rev_1_0.urdf");
    if (path.empty() || !std::ifstream(path).good()) GTEST_SKIP() << "test data missing: " << path;
    const RobotModel model = robot::load_urdf_file(path);
    RobotData data(model);
    const int nj = model.num_joints();
    Eigen::VectorXd qmin(nj), qmax(nj), vmax(nj);
    for (int j = 0; j < nj; ++j) {
        const auto& jt = model.joints[std::size_t(j)];
        qmin[j] = jt.lower, qmax[j] = jt.upper, vmax[j] = jt.velocity > 0 ? jt.velocity : 5.0;
    }
    ThesisStack world(model, OrientationVectorRows::world), plane(model, OrientationVectorRows::target_plane);
    ASSERT_EQ(world.chest->dimension(), 3);
    ASSERT_EQ(plane.chest->dimension(), 2);
    PrioritizedProblem pw(model.nv, 64, 8), pp(model.nv, 64, 8);
    // The retarget pipeline's damping (docs/retarget.md) and the default one.
    for (const SolverSettings settings : {SolverSettings{0.005, 0.002}, SolverSettings{}}) {
        PrioritizedSolver sw(model.nv, 64, 8, settings), sp(model.nv, 64, 8, settings);
        std::mt19937_64 rng(41);
        std::uniform_real_distribution<double> sym(-1.0, 1.0);
        double step_gap = 0.0, residual_gap = 0.0, error_gap = 0.0;
        int damped_world = 0, damped_plane = 0, clamped = 0, trials = 0, other_active_set = 0;
        for (int trial = 0; trial < 200; ++trial) {
            Eigen::VectorXd q = robot::neutral_configuration(model);
            q[2] = 0.75;
            for (int j = 0; j < nj; ++j) {  // a random posture inside the ranges
                const auto& jt = model.joints[std::size_t(j)];
                q[jt.iq] = std::clamp(0.3 * sym(rng), jt.lower, jt.upper);
            }
            Eigen::VectorXd qt = q;
            for (int j = 0; j < nj; ++j) qt[model.joints[std::size_t(j)].iq] += 0.2 * sym(rng);
            world.set_targets(model, data, q, qt);
            plane.set_targets(model, data, q, qt);
            test::update_task_kinematics(model, data, q);
            world.fill(model, data, q, pw);
            plane.fill(model, data, q, pp);
            // Half the trials with one 120 Hz frame's joint box (clamps), half unbounded.
            if (trial % 2 == 0) {
                const double dt = 1.0 / 120.0;
                set_step_bounds(pw, q.tail(nj), qmin, qmax, vmax, dt);
                set_step_bounds(pp, q.tail(nj), qmin, qmax, vmax, dt);
            }
            sw.solve(pw);
            sp.solve(pp);
            ASSERT_NE(sw.report().status, SolveStatus::invalid_problem);
            ASSERT_NE(sp.report().status, SolveStatus::invalid_problem);
            // With damping acting, a bound's release is decided on the undamped gradient
            // (docs/ik-solver.md), a sign test that rounding can flip: such a stack may end on
            // another active set. Those are counted (each must involve a release), not compared.
            const double gap = (sw.step() - sp.step()).cwiseAbs().maxCoeff();
            if (gap > 1e-9) {
                ++other_active_set;
                // The release under damping can be on either side: the 3-row form's rank-2 levels
                // are damped too (epsilon 0.005, trial 38 since session 5's rounding: the 3-row
                // solve damped one level and released twice, the 2-row one once, undamped).
                const auto released_while_damped = [](const SolveReport& r) {
                    return r.released_variables > 0 && r.damped_levels > 0;
                };
                EXPECT_TRUE(released_while_damped(sw.report()) || released_while_damped(sp.report())) << trial;
                continue;
            }
            step_gap = std::max(step_gap, gap);
            for (int l = 0; l < 8; ++l) {
                residual_gap = std::max(residual_gap, std::abs(sw.residual_norm(l) - sp.residual_norm(l)));
                error_gap = std::max(error_gap, std::abs(pw.target(l).norm() - pp.target(l).norm()));
            }
            damped_world += sw.report().damped_levels;
            damped_plane += sp.report().damped_levels;
            clamped += sp.report().clamped_variables;
            ++trials;
        }
        std::printf("epsilon %.3g: step gap %.3g, residual gap %.3g, error norm gap %.3g; damped levels %d (3 rows) "
                    "vs %d (2 rows), %d clamps over %d stacks, %d stacks with another active set\n",
                    settings.epsilon, step_gap, residual_gap, error_gap, damped_world, damped_plane, clamped, trials,
                    other_active_set);
        EXPECT_LE(step_gap, 1e-9);
        EXPECT_LE(residual_gap, 1e-9);
        EXPECT_LE(error_gap, 1e-14);
        EXPECT_GT(clamped, 0);
        EXPECT_LE(other_active_set, 4);  // measured 0 and 2 of 200
        EXPECT_LT(damped_plane, damped_world);
    }
}

}  // namespace
}  // namespace mimic::ik
