// Kinematics and dynamics of src/robot checked against orocos KDL (kdl_parser on the same URDF) and
// against finite differences, on the Unitree G1 and H1 (and samples/robots/hrp2.urdf when present).
// KDL is fixed-base: the floating-base pose of q is composed onto KDL's root-relative results.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <kdl/treejnttojacsolver.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <urdf_parser/urdf_parser.h>

#include "src/robot/center_of_mass.hpp"
#include "src/robot/configuration.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/frame_jacobian.hpp"
#include "src/robot/rnea.hpp"
#include "tests/test_support.hpp"

namespace mimic::robot {
namespace {

std::string hrp2_path() {
    const std::string p = test::source_dir() + "/samples/robots/hrp2.urdf";
    return std::ifstream(p).good() ? p : "";
}

// A small tree that exercises what the Unitree models do not: a general-axis revolute joint, a
// prismatic joint, a continuous joint about -z, rotated joint origins, a fixed link with inertia
// merged into its parent, an inertia-free frame and inertial frames with rotations.
const char* kMixedUrdf = R"(<?xml version="1.0"?>
<robot name="mixed">
  <link name="base"><inertial><origin xyz="0.01 -0.02 0.05" rpy="0.1 0.2 0.3"/><mass value="6"/>
    <inertia ixx="0.3" ixy="0.01" ixz="-0.02" iyy="0.25" iyz="0.03" izz="0.2"/></inertial></link>
  <link name="upper"><inertial><origin xyz="0 0.05 -0.2" rpy="0.4 0 -0.3"/><mass value="4"/>
    <inertia ixx="0.08" ixy="0" ixz="0.004" iyy="0.07" iyz="0" izz="0.02"/></inertial></link>
  <link name="slider"><inertial><origin xyz="0.1 0 0"/><mass value="2.5"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <link name="bracket"><inertial><origin xyz="0 0 0.03" rpy="0 0.5 0"/><mass value="1.5"/>
    <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.005"/></inertial></link>
  <link name="wrist"><inertial><origin xyz="0.02 0.01 -0.04"/><mass value="1"/>
    <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.001"/></inertial></link>
  <link name="tool_tip"/>
  <link name="leg"><inertial><origin xyz="0 0 -0.25"/><mass value="5"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.01"/></inertial></link>
  <link name="sole"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 0.7"/><axis xyz="0.3 -0.5 0.8"/>
    <limit lower="-2" upper="2" effort="100" velocity="5"/></joint>
  <joint name="extend" type="prismatic"><parent link="upper"/><child link="slider"/>
    <origin xyz="0 0 -0.4" rpy="0 0.4 0"/><axis xyz="1 1 0"/>
    <limit lower="-0.2" upper="0.3" effort="500" velocity="1"/></joint>
  <joint name="bracket_mount" type="fixed"><parent link="slider"/><child link="bracket"/>
    <origin xyz="0.2 0 0.05" rpy="1.0 0.2 -0.4"/></joint>
  <joint name="twist" type="continuous"><parent link="bracket"/><child link="wrist"/>
    <origin xyz="0 0.05 0.1"/><axis xyz="0 0 -1"/></joint>
  <joint name="tip_mount" type="fixed"><parent link="wrist"/><child link="tool_tip"/>
    <origin xyz="0.05 0 -0.1" rpy="0 0 1.2"/></joint>
  <joint name="hip" type="revolute"><parent link="base"/><child link="leg"/>
    <origin xyz="0 -0.1 -0.1"/><axis xyz="1 0 0"/><limit lower="-1.5" upper="1.5" effort="100" velocity="5"/></joint>
  <joint name="sole_mount" type="fixed"><parent link="leg"/><child link="sole"/>
    <origin xyz="0.05 0 -0.5" rpy="0 -0.1 0"/></joint>
</robot>)";

std::string mixed_path() {
    const std::string path = test::temp_dir("robot_kinematics_kdl") + "/mixed.urdf";
    std::ofstream(path) << kMixedUrdf;
    return path;
}

struct Robot {
    RobotModel model;
    KDL::Tree tree;
    std::vector<unsigned> kdl_index;  // our joint j -> KDL q_nr
    urdf::ModelInterfaceSharedPtr urdf;
};

Robot load(const std::string& path) {
    Robot r{load_urdf_file(path), KDL::Tree("root"), {}, urdf::parseURDFFile(path)};
    EXPECT_TRUE(kdl_parser::treeFromFile(path, r.tree));
    EXPECT_EQ(r.tree.getNrOfJoints(), static_cast<unsigned>(r.model.num_joints()));
    for (const Joint& j : r.model.joints) {
        bool found = false;
        for (const auto& [name, element] : r.tree.getSegments()) {
            if (GetTreeElementSegment(element).getJoint().getName() == j.name) {
                r.kdl_index.push_back(GetTreeElementQNr(element));
                found = true;
            }
        }
        EXPECT_TRUE(found) << j.name;
    }
    return r;
}

// Base pose anywhere in a 2 m cube with a uniformly random orientation; joints uniform in their
// limits (in [-pi, pi] for continuous joints).
Eigen::VectorXd random_configuration(const RobotModel& m, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::normal_distribution<double> n(0.0, 1.0);
    Eigen::VectorXd q(m.nq);
    q.head<3>() = Eigen::Vector3d(u(rng), u(rng), u(rng));
    Eigen::Vector4d quat(n(rng), n(rng), n(rng), n(rng));
    q.segment<4>(3) = quat.normalized();
    for (const Joint& j : m.joints) {
        const double lo = std::isfinite(j.lower) ? j.lower : -std::numbers::pi;
        const double hi = std::isfinite(j.upper) ? j.upper : std::numbers::pi;
        q[j.iq] = lo + (hi - lo) * 0.5 * (u(rng) + 1.0);
    }
    return q;
}

Eigen::VectorXd random_vector(int n, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) x[i] = u(rng);
    return x;
}

KDL::JntArray kdl_joints(const Robot& r, const Eigen::VectorXd& x, int offset) {
    KDL::JntArray out(r.tree.getNrOfJoints());
    for (int j = 0; j < r.model.num_joints(); ++j) out(r.kdl_index[static_cast<std::size_t>(j)]) = x[offset + j];
    return out;
}

SE3 to_se3(const KDL::Frame& f) {
    SE3 m;
    for (int i = 0; i < 3; ++i) {
        m.p[i] = f.p[i];
        for (int k = 0; k < 3; ++k) m.R(i, k) = f.M(i, k);
    }
    return m;
}

// Angular velocity (world) that takes Ra to Rb in unit time: log(Rb Ra^T).
Eigen::Vector3d rotation_log(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb) {
    const Eigen::AngleAxisd aa(Eigen::Matrix3d(Rb * Ra.transpose()));
    return aa.angle() * aa.axis();
}

// Prints a measured worst error next to the test output (for reports; the EXPECTs assert bounds).
void report(const std::string& what, double value) { std::printf("[ measured ] %s = %.3g\n", what.c_str(), value); }

double potential_energy(const RobotModel& m, RobotData& d, const Eigen::VectorXd& q) {
    update_body_placements(m, d, q);
    return -m.total_mass * m.gravity.dot(center_of_mass(m, d));
}

class Kinematics : public ::testing::TestWithParam<std::string> {
protected:
    void SetUp() override {
        const std::string which = GetParam();
        path_ = which == "g1"   ? test::data_file("robots/unitree_g1/g1_29dof_rev_1_0.urdf")
                : which == "h1" ? test::data_file("robots/unitree_h1/h1_description/urdf/h1.urdf")
                : which == "mixed" ? mixed_path()
                                   : hrp2_path();
        if (path_.empty()) GTEST_SKIP() << which << " URDF absent (hrp2: samples/robots/hrp2.urdf not merged yet)";
    }
    std::string path_;
};

TEST_P(Kinematics, FramePlacementsEqualKdlAt1000Configurations) {
    const Robot r = load(path_);
    RobotData d(r.model);
    KDL::TreeFkSolverPos_recursive fk(r.tree);
    std::mt19937 rng(7);
    double worst_p = 0.0, worst_R = 0.0;
    for (int trial = 0; trial < 1000; ++trial) {
        const Eigen::VectorXd q = random_configuration(r.model, rng);
        forward_kinematics(r.model, d, q);
        const SE3 base = base_placement(q);
        const KDL::JntArray qk = kdl_joints(r, q, 7);
        for (std::size_t f = 0; f < r.model.frames.size(); ++f) {
            KDL::Frame kf;
            ASSERT_GE(fk.JntToCart(qk, kf, r.model.frames[f].name), 0) << r.model.frames[f].name;
            const SE3 expected = base * to_se3(kf);
            worst_p = std::max(worst_p, (d.oMf[f].p - expected.p).cwiseAbs().maxCoeff());
            worst_R = std::max(worst_R, (d.oMf[f].R - expected.R).cwiseAbs().maxCoeff());
        }
        // Body placements are the frames of the links that carry the joints.
        for (std::size_t b = 0; b < r.model.bodies.size(); ++b)
            ASSERT_LT((d.oMi[b].p - d.oMf[static_cast<std::size_t>(r.model.frame_index(r.model.bodies[b].name))].p)
                          .norm(),
                      1e-15);
    }
    report(GetParam() + " FK vs KDL, position (m)", worst_p);
    report(GetParam() + " FK vs KDL, rotation entries", worst_R);
    EXPECT_LT(worst_p, 1e-12);
    EXPECT_LT(worst_R, 1e-12);
}

TEST_P(Kinematics, FrameJacobiansEqualKdlAndFiniteDifferences) {
    const Robot r = load(path_);
    RobotData d(r.model), d2(r.model);
    KDL::TreeJntToJacSolver kdl_jac(r.tree);
    std::mt19937 rng(11);
    const int nv = r.model.nv;
    Eigen::MatrixXd J(6, nv);
    double worst_kdl = 0.0;
    for (int trial = 0; trial < 1000; ++trial) {
        const Eigen::VectorXd q = random_configuration(r.model, rng);
        forward_kinematics(r.model, d, q);
        compute_joint_jacobians(r.model, d);
        const Eigen::Matrix3d R0 = base_placement(q).R;
        const KDL::JntArray qk = kdl_joints(r, q, 7);
        for (std::size_t f = 0; f < r.model.frames.size(); ++f) {
            frame_jacobian(r.model, d, static_cast<int>(f), J);
            KDL::Jacobian kj(r.tree.getNrOfJoints());
            ASSERT_GE(kdl_jac.JntToJac(qk, kj, r.model.frames[f].name), 0);
            for (int j = 0; j < r.model.num_joints(); ++j) {
                const unsigned k = r.kdl_index[static_cast<std::size_t>(j)];
                const Eigen::Vector3d lin = R0 * Eigen::Vector3d(kj(0, k), kj(1, k), kj(2, k));
                const Eigen::Vector3d ang = R0 * Eigen::Vector3d(kj(3, k), kj(4, k), kj(5, k));
                worst_kdl = std::max(worst_kdl, (J.col(6 + j).head<3>() - lin).cwiseAbs().maxCoeff());
                worst_kdl = std::max(worst_kdl, (J.col(6 + j).tail<3>() - ang).cwiseAbs().maxCoeff());
            }
        }
    }
    report(GetParam() + " frame Jacobians vs KDL", worst_kdl);
    EXPECT_LT(worst_kdl, 1e-12);

    // Every column, base ones included, against central differences through integrate().
    const double h = 1e-6;
    double worst_fd = 0.0;
    Eigen::VectorXd qp(r.model.nq), qm(r.model.nq);
    for (int trial = 0; trial < 20; ++trial) {
        const Eigen::VectorXd q = random_configuration(r.model, rng);
        forward_kinematics(r.model, d, q);
        compute_joint_jacobians(r.model, d);
        for (std::size_t f = 0; f < r.model.frames.size(); ++f) {
            frame_jacobian(r.model, d, static_cast<int>(f), J);
            for (int k = 0; k < nv; ++k) {
                const Eigen::VectorXd e = Eigen::VectorXd::Unit(nv, k);
                integrate(r.model, q, h * e, qp);
                integrate(r.model, q, -h * e, qm);
                forward_kinematics(r.model, d2, qp);
                const SE3 plus = d2.oMf[f];
                forward_kinematics(r.model, d2, qm);
                const SE3 minus = d2.oMf[f];
                const Eigen::Vector3d lin = (plus.p - minus.p) / (2 * h);
                const Eigen::Vector3d ang = rotation_log(minus.R, plus.R) / (2 * h);
                worst_fd = std::max(worst_fd, (J.col(k).head<3>() - lin).cwiseAbs().maxCoeff());
                worst_fd = std::max(worst_fd, (J.col(k).tail<3>() - ang).cwiseAbs().maxCoeff());
            }
        }
    }
    report(GetParam() + " frame Jacobians vs finite differences", worst_fd);
    EXPECT_LT(worst_fd, 1e-6);
}

TEST_P(Kinematics, CenterOfMassEqualsKdlSegmentSumAndJacobianEqualsFiniteDifferences) {
    const Robot r = load(path_);
    RobotData d(r.model), d2(r.model);
    KDL::TreeFkSolverPos_recursive fk(r.tree);
    std::mt19937 rng(13);
    // kdl_parser drops the root link's inertia: take it from urdfdom directly.
    ASSERT_TRUE(r.urdf);
    const urdf::LinkConstSharedPtr root = r.urdf->getRoot();
    double root_mass = 0.0;
    Eigen::Vector3d root_com = Eigen::Vector3d::Zero();
    if (root->inertial) {
        root_mass = root->inertial->mass;
        const auto& o = root->inertial->origin.position;
        root_com = Eigen::Vector3d(o.x, o.y, o.z);
    }
    double kdl_mass = root_mass;
    for (const auto& [name, element] : r.tree.getSegments())
        kdl_mass += GetTreeElementSegment(element).getInertia().getMass();
    EXPECT_NEAR(r.model.total_mass, kdl_mass, 1e-12);

    double worst_com = 0.0;
    for (int trial = 0; trial < 1000; ++trial) {
        const Eigen::VectorXd q = random_configuration(r.model, rng);
        forward_kinematics(r.model, d, q);
        const SE3 base = base_placement(q);
        const KDL::JntArray qk = kdl_joints(r, q, 7);
        Eigen::Vector3d moment = root_mass * base.act(root_com);
        for (const auto& [name, element] : r.tree.getSegments()) {
            const KDL::Segment& seg = GetTreeElementSegment(element);
            if (seg.getInertia().getMass() == 0.0) continue;
            KDL::Frame kf;
            ASSERT_GE(fk.JntToCart(qk, kf, name), 0);
            const KDL::Vector cog = seg.getInertia().getCOG();
            moment += seg.getInertia().getMass() * (base * to_se3(kf)).act(Eigen::Vector3d(cog.x(), cog.y(), cog.z()));
        }
        worst_com = std::max(worst_com, (center_of_mass(r.model, d) - moment / kdl_mass).cwiseAbs().maxCoeff());
    }
    report(GetParam() + " CoM vs KDL segments (m)", worst_com);
    EXPECT_LT(worst_com, 1e-12);

    const int nv = r.model.nv;
    Eigen::MatrixXd Jcom(3, nv);
    Eigen::VectorXd qp(r.model.nq), qm(r.model.nq);
    const double h = 1e-6;
    double worst_fd = 0.0;
    for (int trial = 0; trial < 50; ++trial) {
        const Eigen::VectorXd q = random_configuration(r.model, rng);
        forward_kinematics(r.model, d, q);
        compute_joint_jacobians(r.model, d);
        center_of_mass(r.model, d);
        com_jacobian(r.model, d, Jcom);
        // The base translation moves the CoM one for one.
        EXPECT_LT((Jcom.leftCols<3>() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
        for (int k = 0; k < nv; ++k) {
            const Eigen::VectorXd e = Eigen::VectorXd::Unit(nv, k);
            integrate(r.model, q, h * e, qp);
            integrate(r.model, q, -h * e, qm);
            update_body_placements(r.model, d2, qp);
            const Eigen::Vector3d plus = center_of_mass(r.model, d2);
            update_body_placements(r.model, d2, qm);
            const Eigen::Vector3d minus = center_of_mass(r.model, d2);
            worst_fd = std::max(worst_fd, (Jcom.col(k) - (plus - minus) / (2 * h)).cwiseAbs().maxCoeff());
        }
    }
    report(GetParam() + " CoM Jacobian vs finite differences", worst_fd);
    EXPECT_LT(worst_fd, 1e-6);
}

TEST_P(Kinematics, RneaJointTorquesEqualKdlTreeIdSolverOnAFixedBase) {
    const Robot r = load(path_);
    RobotData d(r.model);
    std::mt19937 rng(17);
    const int nv = r.model.nv;
    double worst = 0.0, largest = 0.0;
    for (int trial = 0; trial < 200; ++trial) {
        const Eigen::VectorXd q = random_configuration(r.model, rng);
        Eigen::VectorXd v = 2.0 * random_vector(nv, rng);
        Eigen::VectorXd a = 5.0 * random_vector(nv, rng);
        v.head<6>().setZero();  // base held fixed, as KDL's root
        a.head<6>().setZero();
        const Eigen::VectorXd tau = rnea(r.model, d, q, v, a);
        const Eigen::Vector3d g_base = base_placement(q).R.transpose() * r.model.gravity;
        KDL::TreeIdSolver_RNE kdl_id(r.tree, KDL::Vector(g_base.x(), g_base.y(), g_base.z()));
        KDL::JntArray torques(r.tree.getNrOfJoints());
        ASSERT_GE(kdl_id.CartToJnt(kdl_joints(r, q, 7), kdl_joints(r, v, 6), kdl_joints(r, a, 6), KDL::WrenchMap(),
                                   torques),
                  0);
        for (int j = 0; j < r.model.num_joints(); ++j) {
            const double expected = torques(r.kdl_index[static_cast<std::size_t>(j)]);
            worst = std::max(worst, std::abs(tau[6 + j] - expected));
            largest = std::max(largest, std::abs(expected));
        }
    }
    report(GetParam() + " RNEA joint torques vs KDL (N m)", worst);
    report(GetParam() + " largest KDL torque (N m)", largest);
    EXPECT_GT(largest, 10.0);  // the comparison is on torques of real size (N m)
    EXPECT_LT(worst, 1e-10);
}

TEST_P(Kinematics, RneaMassMatrixGravityAndPowerIdentities) {
    const Robot r = load(path_);
    RobotData d(r.model);
    std::mt19937 rng(19);
    const int nv = r.model.nv;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nv);
    Eigen::VectorXd qp(r.model.nq), qm(r.model.nq);
    Eigen::MatrixXd Jcom(3, nv);
    const double h = 1e-6;
    const auto mass_matrix = [&](const Eigen::VectorXd& q) {
        const Eigen::VectorXd g = rnea(r.model, d, q, zero, zero);
        Eigen::MatrixXd M(nv, nv);
        for (int k = 0; k < nv; ++k) M.col(k) = rnea(r.model, d, q, zero, Eigen::VectorXd::Unit(nv, k)) - g;
        return M;
    };
    for (int trial = 0; trial < 20; ++trial) {
        const Eigen::VectorXd q = random_configuration(r.model, rng);
        const Eigen::VectorXd v = random_vector(nv, rng);
        const Eigen::VectorXd a = random_vector(nv, rng);

        // M(q) from RNEA columns: symmetric positive definite, base block m 1 (translation).
        const Eigen::MatrixXd M = mass_matrix(q);
        EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-10);
        EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff(), 0.0);
        EXPECT_LT((M.topLeftCorner<3, 3>() - r.model.total_mass * Eigen::Matrix3d::Identity()).norm(), 1e-10);

        // tau = M a + b(q, v): RNEA is affine in a.
        const Eigen::VectorXd b = rnea(r.model, d, q, v, zero);
        EXPECT_LT((Eigen::VectorXd(rnea(r.model, d, q, v, a)) - (M * a + b)).cwiseAbs().maxCoeff(), 1e-9);

        // Gravity torques = gradient of the potential m |g| z_com (finite differences), = -m Jcom^T g.
        const Eigen::VectorXd g = rnea(r.model, d, q, zero, zero);
        forward_kinematics(r.model, d, q);
        compute_joint_jacobians(r.model, d);
        center_of_mass(r.model, d);
        com_jacobian(r.model, d, Jcom);
        EXPECT_LT((g + r.model.total_mass * Jcom.transpose() * r.model.gravity).cwiseAbs().maxCoeff(), 1e-10);
        for (int k = 0; k < nv; ++k) {
            const Eigen::VectorXd e = Eigen::VectorXd::Unit(nv, k);
            integrate(r.model, q, h * e, qp);
            integrate(r.model, q, -h * e, qm);
            const double dU = (potential_energy(r.model, d, qp) - potential_energy(r.model, d, qm)) / (2 * h);
            EXPECT_NEAR(g[k], dU, 1e-6) << "dof " << k;
        }

        // Power balance (work-energy): v^T (b - g) = dT/dt at a = 0 = 1/2 v^T dM/dt v, with dM/dt by
        // central differences along q' = v. Checks the Coriolis/centrifugal terms of the floating base.
        integrate(r.model, q, h * v, qp);
        integrate(r.model, q, -h * v, qm);
        const Eigen::MatrixXd Mdot = (mass_matrix(qp) - mass_matrix(qm)) / (2 * h);
        const double power = v.dot(b - g);
        EXPECT_NEAR(power, 0.5 * v.dot(Mdot * v), 1e-6 * std::max(1.0, std::abs(power)));

        // Momentum: linear = m Jcom v; angular about the CoM from the base rows of M v.
        momentum(r.model, d, q, v);
        EXPECT_LT((d.linear_momentum - r.model.total_mass * Jcom * v).cwiseAbs().maxCoeff(), 1e-10);
        // The base rows of M v are the total momentum [linear; angular about the base origin], world.
        const Eigen::VectorXd Mv = M * v;
        const Eigen::Vector3d p0 = base_placement(q).p;
        forward_kinematics(r.model, d, q);
        const Eigen::Vector3d com = center_of_mass(r.model, d);
        EXPECT_LT((Mv.head<3>() - d.linear_momentum).cwiseAbs().maxCoeff(), 1e-10);
        const Eigen::Vector3d angular_about_com = Mv.segment<3>(3) - (com - p0).cross(Eigen::Vector3d(Mv.head<3>()));
        momentum(r.model, d, q, v);
        EXPECT_LT((angular_about_com - d.angular_momentum).cwiseAbs().maxCoeff(), 1e-10);
    }
}

INSTANTIATE_TEST_SUITE_P(Robots, Kinematics, ::testing::Values("g1", "h1", "hrp2", "mixed"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace mimic::robot
