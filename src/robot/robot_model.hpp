// RobotModel: the immutable kinematic tree of a humanoid loaded from URDF (urdfdom), on Eigen.
//
// Floating base. The URDF root link becomes the floating base (a URDF whose root is an inertia-free
// link with a single `floating` joint to a child, the MuJoCo-export idiom, uses that child). The
// configuration and velocity vectors are
//   q = [base x y z, base quaternion qw qx qy qz, joint positions...]         (nq = 7 + nj)
//   v = [base linear velocity (world), base angular velocity (world), joint velocities...]
//                                                                             (nv = 6 + nj)
// The base position is the root link origin in the world; the quaternion (w x y z, the project
// convention) its orientation. The base velocity is world-aligned: v[0:3] is d/dt of q[0:3] and
// v[3:6] the angular velocity in world axes, so integrate() is p += v dt, R = exp(w dt) R.
// Generalized forces dual to v (RNEA output) are [base force (world); base moment about the base
// origin (world); joint torques/forces].
//
// Bodies. Actuated 1-DoF joints (revolute, continuous, prismatic) each start a body; fixed joints are
// merged into their parent body (inertia summed) but every URDF link stays an addressable Frame
// (hands, soles, IMU, toes). Body 0 is the base; bodies are numbered depth first with children in
// the order the file writes their joints (src/robot/urdf_joint_order.hpp), so parent[i] < i, and
// joint j moves body j + 1 with q index 7 + j and v index 6 + j. A file written depth first
// (HRP-2's, Unitree's) gets q in its own joint order. kdl_parser numbers its q_nr in urdfdom's
// order instead (children sorted by name): compare by joint name, not by index.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/robot/spatial.hpp"

namespace mimic::robot {

// How a body moves relative to its parent; the axis-aligned cases avoid a general Rodrigues
// product in the forward-kinematics loop.
enum class JointKind { Base, RevoluteX, RevoluteY, RevoluteZ, Revolute, Prismatic };

struct Body {
    std::string name;    // the URDF link that carries the body's joint (root link for body 0)
    int parent = -1;     // parent body, -1 for the base
    SE3 joint_placement; // parent body frame -> this body frame at zero joint position
    JointKind kind = JointKind::Base;
    Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit joint axis in this body's frame
    int iq = 0;          // index of the joint position in q (0 for the base: 7 entries)
    int iv = 0;          // index of the joint velocity in v (0 for the base: 6 entries)
    SpatialInertia inertia;  // this link plus every link merged into it by fixed joints
};

// An actuated joint with its URDF limits (SI: rad or m, rad/s or m/s, N m or N).
struct Joint {
    std::string name;
    std::string type;  // "revolute", "continuous" or "prismatic"
    int body = 0;      // the body it moves
    int iq = 0;        // index in q
    int iv = 0;        // index in v
    double lower = 0.0, upper = 0.0;  // position limits; -inf/+inf for continuous joints
    double velocity = 0.0;            // velocity limit (0 when the URDF gives none)
    double effort = 0.0;              // effort limit (0 when the URDF gives none)
};

// A named frame rigidly attached to a body: one per URDF link.
struct Frame {
    std::string name;
    int body = 0;
    SE3 placement;  // body frame -> this frame
    bool at_body = false;  // placement is the identity (the link that carries the body's joint)
};

// A visual mesh of a link, path resolved (see load_urdf_file).
struct VisualMesh {
    std::string link;
    int frame = 0;
    std::string uri;   // as written in the URDF
    std::string path;  // resolved file path ("" when it could not be found)
    SE3 origin;        // link frame -> mesh frame
    Eigen::Vector3d scale = Eigen::Vector3d::Ones();
};

// A URDF <collision> element of a link, as written (SI). src/collision/ turns it into a convex proxy.
struct CollisionGeometry {
    enum class Kind { Box, Cylinder, Sphere, Mesh };
    std::string link;
    int frame = 0;
    Kind kind = Kind::Box;
    Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: full edge lengths; cylinder: radius, length, 0;
                                                     // sphere: radius, 0, 0; mesh: unused
    std::string uri;   // mesh: as written in the URDF
    std::string path;  // mesh: resolved file path ("" when it could not be found)
    Eigen::Vector3d scale = Eigen::Vector3d::Ones();  // mesh scale
    SE3 origin;        // link frame -> geometry frame
};

struct RobotModel {
    std::string name;    // <robot name>
    std::string source;  // the URDF file (or the name given to load_urdf_string), for messages
    int nq = 7;
    int nv = 6;
    std::vector<Body> bodies;      // [0] is the floating base
    std::vector<Joint> joints;     // actuated joints, joints[j].body == j + 1
    std::vector<Frame> frames;     // every URDF link
    std::vector<VisualMesh> meshes;
    std::vector<CollisionGeometry> collisions;  // every <collision> of every link, in link order
    std::vector<double> subtree_mass;  // per body: mass of the body and all its descendants
    double total_mass = 0.0;
    Eigen::Vector3d gravity{0.0, 0.0, -9.81};  // world, m/s^2
    std::vector<std::string> warnings;  // links without inertia, missing meshes, ignored tags

    int num_joints() const { return static_cast<int>(joints.size()); }
    int num_bodies() const { return static_cast<int>(bodies.size()); }
    // Index of a frame (URDF link) or joint by name; FormatError "SOURCE: unknown frame 'x'".
    int frame_index(const std::string& name) const;
    int joint_index(const std::string& name) const;
    // -1 when absent.
    int find_frame(const std::string& name) const;
    int find_joint(const std::string& name) const;
};

struct UrdfOptions {
    // Where package://NAME/... is looked up: a folder whose name is NAME, or that contains NAME/.
    std::vector<std::string> package_paths;
};

// Loads a URDF file. Mesh paths: package://NAME/rest through options.package_paths, file://abs as
// is, relative paths against the URDF's folder. A missing mesh or a link without <inertial> is a
// warning in RobotModel::warnings, not a failure. Throws FormatError "FILE: problem" on unreadable
// files, urdfdom parse errors (with its message), and joints it cannot handle (floating or planar
// inside the tree).
RobotModel load_urdf_file(const std::string& path, const UrdfOptions& options = {});

// Same from URDF text; `source` names it in messages, `base_dir` resolves relative mesh paths.
RobotModel load_urdf_string(const std::string& xml, const std::string& source,
                            const std::string& base_dir = ".", const UrdfOptions& options = {});

}  // namespace mimic::robot
