// Kinematics speed on the Unitree G1 (29 DoF) and H1 (19 DoF): src/robot against orocos KDL in the
// same run. Per-frame workload of a whole-body IK: forward kinematics, then the 6D Jacobians of 7
// frames (both feet, pelvis, torso, head or its nearest link, both hands/wrists) and the CoM Jacobian.
// KDL baseline: TreeFkSolverPos_recursive (one call per frame, its API) and TreeJntToJacSolver for
// the same 7 frames; KDL has no CoM Jacobian, so the baseline does less work than mimic.
// Run: build/dev/tests/bench_robot_kinematics --benchmark_repetitions=10 --benchmark_report_aggregates_only
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treejnttojacsolver.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include "src/robot/center_of_mass.hpp"
#include "src/robot/configuration.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/frame_jacobian.hpp"
#include "src/robot/rnea.hpp"
#include "tests/test_support.hpp"

namespace {

using namespace mimic::robot;

struct Setup {
    std::string urdf;
    std::vector<std::string> frames;  // the 7 task frames
};

Setup setup(const std::string& robot) {
    if (robot == "g1")
        return {mimic::test::data_file("robots/unitree_g1/g1_29dof_rev_1_0.urdf"),
                {"left_ankle_roll_link", "right_ankle_roll_link", "pelvis", "torso_link", "head_link",
                 "left_rubber_hand", "right_rubber_hand"}};
    // H1 has no head link or hands: the head camera and the elbows (its last arm links).
    return {mimic::test::data_file("robots/unitree_h1/h1_description/urdf/h1.urdf"),
            {"left_ankle_link", "right_ankle_link", "pelvis", "torso_link", "d435_rgb_module_link", "left_elbow_link",
             "right_elbow_link"}};
}

std::vector<Eigen::VectorXd> configurations(const RobotModel& model) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Eigen::VectorXd> qs;
    for (int i = 0; i < 64; ++i) {
        Eigen::VectorXd q = neutral_configuration(model);
        q.head<3>() = Eigen::Vector3d(u(rng), u(rng), 0.8);
        Eigen::Vector4d quat(1.0, 0.2 * u(rng), 0.2 * u(rng), u(rng));
        q.segment<4>(3) = quat.normalized();
        for (const Joint& j : model.joints) q[j.iq] = j.lower + (j.upper - j.lower) * u(rng);
        qs.push_back(q);
    }
    return qs;
}

struct Fixture {
    explicit Fixture(const std::string& robot) : s(setup(robot)) {
        if (s.urdf.empty()) return;
        model = load_urdf_file(s.urdf);
        qs = configurations(model);
        for (const std::string& f : s.frames) frame_ids.push_back(model.frame_index(f));
        kdl_parser::treeFromFile(s.urdf, tree);
        for (const Joint& j : model.joints)
            for (const auto& [name, element] : tree.getSegments())
                if (GetTreeElementSegment(element).getJoint().getName() == j.name)
                    kdl_index.push_back(GetTreeElementQNr(element));
        for (const Eigen::VectorXd& q : qs) {
            KDL::JntArray qk(tree.getNrOfJoints());
            for (int j = 0; j < model.num_joints(); ++j) qk(kdl_index[static_cast<std::size_t>(j)]) = q[7 + j];
            kdl_qs.push_back(qk);
        }
    }
    Setup s;
    RobotModel model;
    std::vector<Eigen::VectorXd> qs;
    std::vector<int> frame_ids;
    KDL::Tree tree{"root"};
    std::vector<unsigned> kdl_index;
    std::vector<KDL::JntArray> kdl_qs;
};

const Fixture& fixture(const std::string& robot) {
    static const Fixture g1("g1"), h1("h1");
    return robot == "g1" ? g1 : h1;
}

void BM_Mimic_FK(benchmark::State& state, const std::string& robot) {
    const Fixture& f = fixture(robot);
    if (f.s.urdf.empty()) return state.SkipWithError("robot data missing");
    RobotData data(f.model);
    std::size_t i = 0;
    for (auto _ : state) {
        forward_kinematics(f.model, data, f.qs[i++ % f.qs.size()]);
        benchmark::DoNotOptimize(data.oMf.back().p.data());
    }
}

void BM_Mimic_FK_7FrameJacobians_CoMJacobian(benchmark::State& state, const std::string& robot) {
    const Fixture& f = fixture(robot);
    if (f.s.urdf.empty()) return state.SkipWithError("robot data missing");
    RobotData data(f.model);
    Eigen::MatrixXd J(6 * 7 + 3, f.model.nv);  // stacked as an IK would
    std::size_t i = 0;
    for (auto _ : state) {
        forward_kinematics(f.model, data, f.qs[i++ % f.qs.size()]);
        compute_joint_jacobians(f.model, data);
        for (std::size_t k = 0; k < f.frame_ids.size(); ++k)
            frame_jacobian(f.model, data, f.frame_ids[k], J.middleRows(6 * static_cast<Eigen::Index>(k), 6));
        center_of_mass(f.model, data);
        com_jacobian(f.model, data, J.bottomRows(3));
        benchmark::DoNotOptimize(J.data());
    }
}

void BM_Mimic_RNEA(benchmark::State& state, const std::string& robot) {
    const Fixture& f = fixture(robot);
    if (f.s.urdf.empty()) return state.SkipWithError("robot data missing");
    RobotData data(f.model);
    const Eigen::VectorXd v = Eigen::VectorXd::Constant(f.model.nv, 0.3);
    const Eigen::VectorXd a = Eigen::VectorXd::Constant(f.model.nv, -0.2);
    std::size_t i = 0;
    for (auto _ : state) benchmark::DoNotOptimize(rnea(f.model, data, f.qs[i++ % f.qs.size()], v, a).data());
}

// KDL FK of every link frame (one JntToCart per frame: its tree API) -- the baseline of BM_Mimic_FK.
void BM_KDL_FK(benchmark::State& state, const std::string& robot) {
    const Fixture& f = fixture(robot);
    if (f.s.urdf.empty()) return state.SkipWithError("robot data missing");
    KDL::TreeFkSolverPos_recursive fk(f.tree);
    KDL::Frame out;
    std::size_t i = 0;
    for (auto _ : state) {
        const KDL::JntArray& q = f.kdl_qs[i++ % f.kdl_qs.size()];
        for (const Frame& frame : f.model.frames) fk.JntToCart(q, out, frame.name);
        benchmark::DoNotOptimize(out.p.data);
    }
}

// KDL FK + Jacobian of the same 7 frames (no CoM Jacobian: KDL has none).
void BM_KDL_FK_7FrameJacobians(benchmark::State& state, const std::string& robot) {
    const Fixture& f = fixture(robot);
    if (f.s.urdf.empty()) return state.SkipWithError("robot data missing");
    KDL::TreeFkSolverPos_recursive fk(f.tree);
    KDL::TreeJntToJacSolver jac(f.tree);
    KDL::Frame out;
    KDL::Jacobian J(f.tree.getNrOfJoints());
    std::size_t i = 0;
    for (auto _ : state) {
        const KDL::JntArray& q = f.kdl_qs[i++ % f.kdl_qs.size()];
        for (const std::string& name : f.s.frames) {
            fk.JntToCart(q, out, name);
            jac.JntToJac(q, J, name);
        }
        benchmark::DoNotOptimize(J.data.data());
    }
}

BENCHMARK_CAPTURE(BM_Mimic_FK, g1, std::string("g1"));
BENCHMARK_CAPTURE(BM_KDL_FK, g1, std::string("g1"));
BENCHMARK_CAPTURE(BM_Mimic_FK_7FrameJacobians_CoMJacobian, g1, std::string("g1"));
BENCHMARK_CAPTURE(BM_KDL_FK_7FrameJacobians, g1, std::string("g1"));
BENCHMARK_CAPTURE(BM_Mimic_RNEA, g1, std::string("g1"));
BENCHMARK_CAPTURE(BM_Mimic_FK, h1, std::string("h1"));
BENCHMARK_CAPTURE(BM_KDL_FK, h1, std::string("h1"));
BENCHMARK_CAPTURE(BM_Mimic_FK_7FrameJacobians_CoMJacobian, h1, std::string("h1"));
BENCHMARK_CAPTURE(BM_KDL_FK_7FrameJacobians, h1, std::string("h1"));
BENCHMARK_CAPTURE(BM_Mimic_RNEA, h1, std::string("h1"));

}  // namespace

BENCHMARK_MAIN();
