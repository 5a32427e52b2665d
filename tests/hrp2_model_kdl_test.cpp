// The built-in HRP-2-class robot (samples/robots/hrp2.urdf) against the published HRP-2 figures
// (Kaneko et al. 2004, REFERENCE.md section 9), measured with urdfdom and KDL (independent of
// mimic's own kinematics): mass, joint order and ranges, height, ankle height, width and depth,
// CoM at half-sitting, and left/right symmetry.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <urdf_parser/urdf_parser.h>

#include "src/robot/robot_map.hpp"
#include "src/robot/robot_model.hpp"
#include "test_support.hpp"

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string hrp2_urdf() { return mimic::test::source_dir() + "/samples/robots/hrp2.urdf"; }

// OpenHRP joint order of HRP-2.
std::vector<std::string> openhrp_order() {
    std::vector<std::string> names;
    for (const char* limb : {"RLEG", "LLEG"}) {
        for (int i = 0; i < 6; ++i) names.push_back(std::string(limb) + "_JOINT" + std::to_string(i));
    }
    for (const char* n : {"CHEST_JOINT0", "CHEST_JOINT1", "HEAD_JOINT0", "HEAD_JOINT1"}) {
        names.push_back(n);
    }
    for (const char* side : {"R", "L"}) {
        for (int i = 0; i < 6; ++i) names.push_back(std::string(side) + "ARM_JOINT" + std::to_string(i));
        names.push_back(std::string(side) + "HAND_JOINT0");
    }
    return names;
}

struct Range {
    double lower_deg, upper_deg;
    bool mirrored;  // roll or yaw: the left side negates and swaps the range
};

// Kaneko et al. 2004 range table (right side), restated from REFERENCE.md section 9.
std::map<std::string, Range> right_side_table() {
    return {
        {"LEG_JOINT0", {-45, 30, true}},    {"LEG_JOINT1", {-35, 20, true}},
        {"LEG_JOINT2", {-125, 42, false}},  {"LEG_JOINT3", {0, 150, false}},
        {"LEG_JOINT4", {-75, 42, false}},   {"LEG_JOINT5", {-20, 35, true}},
        {"ARM_JOINT0", {-180, 60, false}},  {"ARM_JOINT1", {-95, 10, true}},
        {"ARM_JOINT2", {-90, 90, true}},    {"ARM_JOINT3", {-135, 0, false}},
        {"ARM_JOINT4", {-90, 90, true}},    {"ARM_JOINT5", {-90, 90, false}},
        {"HAND_JOINT0", {-16, 60, false}},
    };
}

std::map<std::string, Range> full_table() {
    std::map<std::string, Range> table = {
        {"CHEST_JOINT0", {-45, 45, false}}, {"CHEST_JOINT1", {-5, 60, false}},
        {"HEAD_JOINT0", {-45, 45, false}},  {"HEAD_JOINT1", {-30, 45, false}},
    };
    for (const auto& [suffix, r] : right_side_table()) {
        table["R" + suffix] = r;
        table["L" + suffix] = r.mirrored ? Range{-r.upper_deg, -r.lower_deg, true} : r;
    }
    return table;
}

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}

class Hrp2Model : public ::testing::Test {
protected:
    // Parsed once: kdl_parser warns on every parse that it drops the root (WAIST) inertia.
    static void SetUpTestSuite() {
        model_ = urdf::parseURDFFile(hrp2_urdf());
        tree_loaded_ = kdl_parser::treeFromFile(hrp2_urdf(), tree_);
    }

    void SetUp() override {
        ASSERT_TRUE(model_ != nullptr) << "urdfdom refused " << hrp2_urdf();
        ASSERT_TRUE(tree_loaded_) << "kdl_parser refused " << hrp2_urdf();
        for (const auto& [name, element] : tree_.getSegments()) {
            const KDL::Segment& segment = GetTreeElementSegment(element);
            if (segment.getJoint().getType() != KDL::Joint::None) {
                q_index_[segment.getJoint().getName()] = GetTreeElementQNr(element);
            }
        }
    }

    KDL::JntArray configuration(const std::map<std::string, double>& angles) const {
        KDL::JntArray q(tree_.getNrOfJoints());
        for (const auto& [name, angle] : angles) q(q_index_.at(name)) = angle;
        return q;
    }

    // Pose of `link` in the WAIST (root) frame.
    KDL::Frame pose(const KDL::JntArray& q, const std::string& link) const {
        KDL::TreeFkSolverPos_recursive fk(tree_);
        KDL::Frame f;
        EXPECT_GE(fk.JntToCart(q, f, link), 0) << link;
        return f;
    }

    // Centre of mass in the WAIST frame. KDL drops the root link's inertia (a KDL root has
    // none), so the root is added from the URDF.
    KDL::Vector com(const KDL::JntArray& q) const {
        const auto& root_inertial = model_->getRoot()->inertial;
        double mass = root_inertial->mass;
        KDL::Vector moment = mass * KDL::Vector(root_inertial->origin.position.x,
                                                root_inertial->origin.position.y,
                                                root_inertial->origin.position.z);
        for (const auto& [name, element] : tree_.getSegments()) {
            const KDL::RigidBodyInertia& inertia = GetTreeElementSegment(element).getInertia();
            if (inertia.getMass() <= 0.0) continue;
            moment += inertia.getMass() * (pose(q, name) * inertia.getCOG());
            mass += inertia.getMass();
        }
        return moment / mass;
    }

    static inline urdf::ModelInterfaceSharedPtr model_;
    static inline KDL::Tree tree_{"root"};
    static inline bool tree_loaded_ = false;
    std::map<std::string, unsigned int> q_index_;
};

TEST_F(Hrp2Model, RootIsTheWaistAndMassIs58Kg) {
    EXPECT_EQ(model_->getRoot()->name, "WAIST");
    double urdf_mass = 0.0;
    std::vector<urdf::LinkSharedPtr> links;
    model_->getLinks(links);
    for (const auto& link : links) {
        if (link->inertial) urdf_mass += link->inertial->mass;
    }
    EXPECT_NEAR(urdf_mass, 58.0, 1e-9);
    double kdl_mass = 0.0;
    for (const auto& [name, element] : tree_.getSegments()) {
        kdl_mass += GetTreeElementSegment(element).getInertia().getMass();
    }
    EXPECT_NEAR(kdl_mass + model_->getRoot()->inertial->mass, 58.0, 1e-9);
}

TEST_F(Hrp2Model, ThirtyJointsInOpenHrpOrder) {
    EXPECT_EQ(tree_.getNrOfJoints(), 30u);
    // The order of the joint elements in the file (urdfdom and KDL keep joints in maps).
    const std::string text = read_text(hrp2_urdf());
    // A plain scan (std::regex trips false warnings of g++ 12 under the sanitizers).
    const std::string open = "<joint name=\"";
    std::vector<std::string> in_file;
    for (auto at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
        const auto name_end = text.find('"', at + open.size());
        ASSERT_NE(name_end, std::string::npos);
        const std::string revolute = "\" type=\"revolute\"";
        if (text.compare(name_end, revolute.size(), revolute) == 0) {
            in_file.push_back(text.substr(at + open.size(), name_end - at - open.size()));
        }
    }
    EXPECT_EQ(in_file, openhrp_order());
}

// hrpsys .pos exports and OpenHRP tools index joints by this order: the robot model's q must
// follow it (urdfdom alone gives CHEST, HEAD, LARM, LHAND, LLEG, RARM, ... by name).
TEST_F(Hrp2Model, RobotModelOrdersItsJointsAsTheFileAndOpenHrp) {
    const mimic::robot::RobotModel m = mimic::robot::load_urdf_file(hrp2_urdf());
    std::vector<std::string> names;
    for (const auto& joint : m.joints) names.push_back(joint.name);
    EXPECT_EQ(names, openhrp_order());
    EXPECT_EQ(names.front(), "RLEG_JOINT0");
    EXPECT_EQ(names[12], "CHEST_JOINT0");
    EXPECT_EQ(names.back(), "LHAND_JOINT0");
    for (int j = 0; j < m.num_joints(); ++j) EXPECT_EQ(m.joints[std::size_t(j)].iq, 7 + j);
}

TEST_F(Hrp2Model, RangesAreThePublishedTable) {
    const auto table = full_table();
    ASSERT_EQ(table.size(), 30u);
    for (const auto& [name, range] : table) {
        const auto joint = model_->getJoint(name);
        ASSERT_TRUE(joint != nullptr && joint->limits != nullptr) << name;
        EXPECT_NEAR(joint->limits->lower, range.lower_deg * kDeg, 1e-6) << name;
        EXPECT_NEAR(joint->limits->upper, range.upper_deg * kDeg, 1e-6) << name;
        EXPECT_GE(joint->limits->velocity, 3.0) << name;
        EXPECT_LE(joint->limits->velocity, 6.0) << name;
        EXPECT_GT(joint->limits->effort, 0.0) << name;
    }
}

TEST_F(Hrp2Model, StandsAt1539mWithTheAnkle105mmAboveTheSole) {
    const KDL::JntArray q(tree_.getNrOfJoints());
    // The head's visual box (its collision proxy is the sphere inside it).
    const auto head = model_->getLink("HEAD_LINK1");
    ASSERT_TRUE(head->visual != nullptr);
    const auto* box = dynamic_cast<const urdf::Box*>(head->visual->geometry.get());
    ASSERT_TRUE(box != nullptr);
    const KDL::Vector top_local(head->visual->origin.position.x,
                                head->visual->origin.position.y,
                                head->visual->origin.position.z + box->dim.z / 2);
    const double top = (pose(q, "HEAD_LINK1") * top_local).z();
    for (const char* side : {"RLEG", "LLEG"}) {
        const double sole = pose(q, std::string(side) + "_SOLE").p.z();
        const double ankle = pose(q, std::string(side) + "_LINK5").p.z();
        EXPECT_NEAR(top - sole, 1.539, 0.005) << side;
        EXPECT_NEAR(ankle - sole, 0.105, 1e-9) << side;
        RecordProperty(std::string(side) + "_height_m", std::to_string(top - sole));
    }
}

// Axis-aligned bounds of every visual shape at q = 0 (all shapes are unrotated there).
TEST_F(Hrp2Model, WidthAndDepthAreThePublishedOnes) {
    const KDL::JntArray q(tree_.getNrOfJoints());
    KDL::Vector lo(1e9, 1e9, 1e9), hi(-1e9, -1e9, -1e9);
    std::vector<urdf::LinkSharedPtr> links;
    model_->getLinks(links);
    for (const auto& link : links) {
        if (!link->visual) continue;
        const auto& c = link->visual;
        KDL::Vector half;
        if (const auto* b = dynamic_cast<const urdf::Box*>(c->geometry.get())) {
            half = KDL::Vector(b->dim.x / 2, b->dim.y / 2, b->dim.z / 2);
        } else if (const auto* cyl = dynamic_cast<const urdf::Cylinder*>(c->geometry.get())) {
            half = KDL::Vector(cyl->radius, cyl->radius, cyl->length / 2);
        } else {
            FAIL() << link->name << ": only boxes and cylinders expected";
        }
        const KDL::Frame f = link->name == "WAIST" ? KDL::Frame::Identity() : pose(q, link->name);
        const KDL::Vector centre = f * KDL::Vector(c->origin.position.x, c->origin.position.y,
                                                   c->origin.position.z);
        for (int i = 0; i < 3; ++i) {
            lo(i) = std::min(lo(i), centre(i) - half(i));
            hi(i) = std::max(hi(i), centre(i) + half(i));
        }
    }
    EXPECT_NEAR(hi.y() - lo.y(), 0.621, 0.005);  // width, arms down
    EXPECT_NEAR(hi.x() - lo.x(), 0.355, 0.005);  // depth
    EXPECT_NEAR(hi.z() - lo.z(), 1.539, 0.005);  // sole to head top
}

// Each inertia is the solid box or cylinder of the link's shape, about its centre.
TEST_F(Hrp2Model, InertiasFollowFromTheShapes) {
    std::vector<urdf::LinkSharedPtr> links;
    model_->getLinks(links);
    int checked = 0;
    for (const auto& link : links) {
        if (!link->inertial) continue;
        ASSERT_TRUE(link->visual != nullptr) << link->name;
        const auto& in = *link->inertial;
        const auto& shape = *link->visual;  // the inertia is the visual shape's
        EXPECT_NEAR(in.origin.position.z, shape.origin.position.z, 1e-12) << link->name;
        EXPECT_NEAR(in.origin.position.x, shape.origin.position.x, 1e-12) << link->name;
        double ixx = 0, iyy = 0, izz = 0;
        const double m = in.mass;
        if (const auto* b = dynamic_cast<const urdf::Box*>(shape.geometry.get())) {
            ixx = m * (b->dim.y * b->dim.y + b->dim.z * b->dim.z) / 12;
            iyy = m * (b->dim.x * b->dim.x + b->dim.z * b->dim.z) / 12;
            izz = m * (b->dim.x * b->dim.x + b->dim.y * b->dim.y) / 12;
        } else if (const auto* c = dynamic_cast<const urdf::Cylinder*>(shape.geometry.get())) {
            ixx = iyy = m * (3 * c->radius * c->radius + c->length * c->length) / 12;
            izz = m * c->radius * c->radius / 2;
        }
        // The file stores 6 significant digits.
        EXPECT_NEAR(in.ixx, ixx, 1e-5 * ixx) << link->name;
        EXPECT_NEAR(in.iyy, iyy, 1e-5 * iyy) << link->name;
        EXPECT_NEAR(in.izz, izz, 1e-5 * izz) << link->name;
        EXPECT_EQ(in.ixy, 0.0);
        ++checked;
    }
    EXPECT_EQ(checked, 31);  // every link but the six fixed frames
}

TEST_F(Hrp2Model, HalfSittingCoMIsNearThePublished814mm) {
    const mimic::robot::RobotMap map = mimic::robot::load_robot_map(mimic::robot::builtin_robot_map_path("hrp2"),
                                                      mimic::robot::read_urdf_summary(hrp2_urdf()));
    std::map<std::string, double> angles(map.posture.begin(), map.posture.end());
    const KDL::JntArray q = configuration(angles);
    const KDL::Frame right_sole = pose(q, "RLEG_SOLE");
    const KDL::Frame left_sole = pose(q, "LLEG_SOLE");
    // Hip + knee + ankle pitch = 0: both soles flat and level.
    for (const KDL::Frame* sole : {&right_sole, &left_sole}) {
        double roll, pitch, yaw;
        sole->M.GetRPY(roll, pitch, yaw);
        EXPECT_NEAR(std::abs(roll) + std::abs(pitch) + std::abs(yaw), 0.0, 1e-8);
    }
    EXPECT_NEAR(right_sole.p.z(), left_sole.p.z(), 1e-12);
    const KDL::Vector c = com(q);
    const double height = c.z() - right_sole.p.z();
    RecordProperty("half_sitting_com_height_m", std::to_string(height));
    std::printf("half-sitting CoM: %.4f m above the floor (HRP-2: about 0.814 m), %.4f m ahead "
                "of the ankles\n", height, c.x() - right_sole.p.x());
    EXPECT_NEAR(height, 0.814, 0.02);
    // The ground projection lies in the support polygon: between the feet and over the soles.
    const auto& sole = map.right_foot.sole;
    const double ahead = c.x() - right_sole.p.x() - sole.center.x();
    EXPECT_LT(std::abs(ahead), sole.length / 2);
    EXPECT_NEAR(c.y(), 0.0, 1e-9);
}

// Mirroring a leg in the sagittal plane (y -> -y) keeps pitch angles and negates roll and yaw;
// the left sole must then be the mirror image of the right one: p_l = S p_r, R_l = S R_r S.
TEST_F(Hrp2Model, LegsAndArmsAreMirrorImages) {
    const auto table = full_table();
    std::mt19937 rng(20040426);
    const KDL::Rotation S(1, 0, 0, 0, -1, 0, 0, 0, 1);
    for (int trial = 0; trial < 50; ++trial) {
        std::map<std::string, double> angles;
        for (const auto& [suffix, range] : right_side_table()) {
            std::uniform_real_distribution<double> draw(range.lower_deg * kDeg,
                                                        range.upper_deg * kDeg);
            const double right = draw(rng);
            angles["R" + suffix] = right;
            angles["L" + suffix] = range.mirrored ? -right : right;
        }
        const KDL::JntArray q = configuration(angles);
        for (const auto& [right_link, left_link] :
             {std::pair{"RLEG_SOLE", "LLEG_SOLE"}, std::pair{"RARM_WRIST", "LARM_WRIST"}}) {
            const KDL::Frame r = pose(q, right_link);
            const KDL::Frame l = pose(q, left_link);
            const KDL::Vector mirrored_p = S * r.p;
            const KDL::Rotation mirrored_R = S * r.M * S;
            for (int i = 0; i < 3; ++i) {
                EXPECT_NEAR(l.p(i), mirrored_p(i), 1e-12) << left_link << " trial " << trial;
                for (int j = 0; j < 3; ++j) {
                    EXPECT_NEAR(l.M(i, j), mirrored_R(i, j), 1e-12) << left_link;
                }
            }
        }
    }
}

}  // namespace
