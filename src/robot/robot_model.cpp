// URDF -> RobotModel: walks urdfdom's link tree depth first, children in the order the file writes
// their joints (urdfdom sorts them by name), starts a body at each actuated joint and merges
// fixed-joint children (inertia by the parallel-axis theorem) into their parent body. A file
// written depth first (HRP-2's, Unitree's) therefore gets q in exactly its own joint order.
#include "src/robot/robot_model.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <unordered_map>
#include <vector>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "formats/format_error.hpp"
#include "formats/text_file.hpp"
#include "src/robot/urdf_joint_order.hpp"
#include "src/robot/urdf_validity.hpp"

namespace mimic::robot {
namespace {

namespace fs = std::filesystem;

// Numbers beyond these are not a robot but a broken file; rejecting them keeps every kinematic
// and dynamic output finite.
constexpr double kMaxLength = 1e4;   // m
constexpr double kMaxMass = 1e6;     // kg, and kg m^2 for inertia entries

bool finite(const urdf::Pose& pose) {
    const auto& t = pose.position;
    const auto& r = pose.rotation;
    const auto ok = [](double x, double bound) { return std::isfinite(x) && std::abs(x) <= bound; };
    return ok(t.x, kMaxLength) && ok(t.y, kMaxLength) && ok(t.z, kMaxLength) && ok(r.x, 2.0) && ok(r.y, 2.0) &&
           ok(r.z, 2.0) && ok(r.w, 2.0) && (r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w) > 0.5;
}

SE3 to_se3(const urdf::Pose& pose) {
    const Eigen::Quaterniond quat(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
    SE3 m;
    m.R = quat.normalized().toRotationMatrix();
    m.p = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
    return m;
}

// Collects urdfdom's error messages while it parses (it reports them through console_bridge only),
// on one line: the first says what ("Unable to parse component [nan]"), the next where ("... for
// joint [KNEE]").
class CaptureErrors : public console_bridge::OutputHandler {
public:
    void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
        if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
        std::string line = text;
        while (!line.empty() && (line.back() == '\n' || line.back() == '.' || line.back() == ' ')) line.pop_back();
        for (char& c : line)
            if (c == '\n') c = ' ';
        if (!line.empty()) errors += (errors.empty() ? "" : "; ") + line;
    }
    std::string errors;
};

struct ParsedUrdf {
    urdf::ModelInterfaceSharedPtr model;
    // What urdfdom logged although it returned a model: it drops an <inertial> it cannot read
    // (mass "nan" leaves a massless link) and goes on, which must not pass silently.
    std::string dropped;
};

// Offset of the first byte that is a NUL or not part of a complete UTF-8 sequence; npos if none.
// Checked before urdfdom sees the text: Debian's TinyXML 2.6.2 reads past the end of the buffer on a
// truncated multi-byte sequence (found by fuzz_urdf_model).
std::size_t first_invalid_utf8(const std::string& text) {
    const std::size_t n = text.size();
    for (std::size_t i = 0; i < n;) {
        const auto c = static_cast<unsigned char>(text[i]);
        std::size_t extra = 0;
        if (c == 0) return i;
        if (c < 0x80) extra = 0;
        else if (c >= 0xC2 && c <= 0xDF) extra = 1;
        else if (c >= 0xE0 && c <= 0xEF) extra = 2;
        else if (c >= 0xF0 && c <= 0xF4) extra = 3;
        else return i;
        if (extra > 0 && i + extra >= n) return i;  // truncated sequence
        for (std::size_t k = 1; k <= extra; ++k)
            if ((static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) return i;
        i += 1 + extra;
    }
    return std::string::npos;
}

ParsedUrdf parse_urdf(const std::string& xml, const std::string& source) {
    if (const std::size_t bad = first_invalid_utf8(xml); bad != std::string::npos)
        throw FormatError(source, "not UTF-8 text (byte " + std::to_string(bad) + ")");
    if (const std::string tree = joint_tree_problem(xml); !tree.empty()) throw FormatError(source, tree);
    // console_bridge's handler is process-global: serialize parses that swap it.
    static std::mutex parse_mutex;
    const std::lock_guard<std::mutex> lock(parse_mutex);
    CaptureErrors capture;
    console_bridge::useOutputHandler(&capture);
    ParsedUrdf parsed;
    try {
        parsed.model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
        capture.log(e.what(), console_bridge::CONSOLE_BRIDGE_LOG_ERROR, "", 0);
    }
    console_bridge::restorePreviousOutputHandler();
    if (!parsed.model)
        throw FormatError(source, "URDF parse error: " + (capture.errors.empty() ? "not a valid URDF" : capture.errors));
    parsed.dropped = capture.errors;
    return parsed;
}

// Everything wrong with a parsed file that urdfdom let through, for urdf_problems and the loader.
std::vector<std::string> problems_of(const ParsedUrdf& parsed) {
    std::vector<std::string> problems;
    if (!parsed.dropped.empty()) problems.push_back("URDF parse error: " + parsed.dropped);
    for (std::string& p : physical_problems(*parsed.model)) problems.push_back(std::move(p));
    return problems;
}

std::string read_urdf_text(const std::string& path) {
    return read_text_file(path, "URDF file");
}

class TreeBuilder {
public:
    TreeBuilder(RobotModel& model, std::string base_dir, const UrdfOptions& options,
                const std::vector<std::string>& joints_in_file_order)
        : m_(model), base_dir_(std::move(base_dir)), options_(options),
          unranked_(joints_in_file_order.size()) {
        for (std::size_t i = 0; i < joints_in_file_order.size(); ++i) file_rank_.emplace(joints_in_file_order[i], i);
    }

    void build(const urdf::ModelInterface& urdf) {
        urdf::LinkConstSharedPtr root = urdf.getRoot();
        if (!root) throw FormatError(m_.source, "URDF has no root link");
        // MuJoCo-export idiom: <link name="world"/> + floating joint -> the child is the base.
        if (!root->inertial && root->child_joints.size() == 1 &&
            root->child_joints[0]->type == urdf::Joint::FLOATING) {
            m_.warnings.push_back("root link '" + root->name + "' and its floating joint '" +
                                  root->child_joints[0]->name + "' replaced by the floating base");
            root = urdf.getLink(root->child_joints[0]->child_link_name);
        }
        Body base;
        base.name = root->name;
        base.kind = JointKind::Base;
        m_.bodies.push_back(base);
        accumulators_.emplace_back();
        visit(*root, 0, SE3::identity());
        finish_inertias();
    }

private:
    // Mass, first moment and second moment about the body origin, summed over merged links.
    struct Accumulator {
        double mass = 0.0;
        Eigen::Vector3d first = Eigen::Vector3d::Zero();
        Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
    };

    void visit(const urdf::Link& link, int body, const SE3& body_M_link) {
        const bool at_body = body_M_link.R == Eigen::Matrix3d::Identity() && body_M_link.p.isZero(0.0);
        m_.frames.push_back(Frame{link.name, body, body_M_link, at_body});
        const int frame = static_cast<int>(m_.frames.size()) - 1;
        add_inertia(link, body, body_M_link);
        add_visuals(link, frame);
        add_collisions(link, frame);
        // urdfdom fills child_joints and child_links together, in the same order (by name); visit
        // them in file order (a joint the scan did not see goes last, in urdfdom's order).
        const std::size_t children = std::min(link.child_joints.size(), link.child_links.size());
        std::vector<std::size_t> order(children);
        std::vector<std::size_t> rank(children);
        for (std::size_t k = 0; k < children; ++k) {
            order[k] = k;
            const urdf::Joint* joint = link.child_joints[k].get();
            rank[k] = joint ? file_rank(joint->name) : unranked_;
        }
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rank[a] < rank[b]; });
        for (const std::size_t k : order) {
            const urdf::Joint* joint = link.child_joints[k].get();
            const urdf::Link* child = link.child_links[k].get();
            if (!joint || !child) throw FormatError(m_.source, "link '" + link.name + "' has a broken child");
            if (!finite(joint->parent_to_joint_origin_transform))
                throw FormatError(m_.source, "joint '" + joint->name + "' has a non-finite or huge <origin>");
            const SE3 body_M_joint = body_M_link * to_se3(joint->parent_to_joint_origin_transform);
            switch (joint->type) {
                case urdf::Joint::FIXED:
                    visit(*child, body, body_M_joint);
                    break;
                case urdf::Joint::REVOLUTE:
                case urdf::Joint::CONTINUOUS:
                case urdf::Joint::PRISMATIC:
                    visit(*child, add_body(*joint, body, body_M_joint), SE3::identity());
                    break;
                case urdf::Joint::FLOATING:
                case urdf::Joint::PLANAR:
                    throw FormatError(m_.source, "joint '" + joint->name + "' is " +
                                                     (joint->type == urdf::Joint::FLOATING ? "floating" : "planar") +
                                                     ": only revolute, continuous, prismatic and fixed "
                                                     "joints are supported inside the tree");
                default:
                    throw FormatError(m_.source, "joint '" + joint->name + "' has an unknown type");
            }
        }
    }

    std::size_t file_rank(const std::string& joint_name) const {
        const auto it = file_rank_.find(joint_name);
        return it == file_rank_.end() ? unranked_ : it->second;
    }

    int add_body(const urdf::Joint& joint, int parent, const SE3& parent_M_joint) {
        const Eigen::Vector3d raw(joint.axis.x, joint.axis.y, joint.axis.z);
        if (!(raw.norm() > 1e-12) || !raw.allFinite())
            throw FormatError(m_.source, "joint '" + joint.name + "' has a zero axis");
        const Eigen::Vector3d axis = raw.normalized();
        Body body;
        body.name = joint.child_link_name;
        body.parent = parent;
        body.joint_placement = parent_M_joint;
        body.axis = axis;
        const int nj = m_.num_joints();
        body.iq = 7 + nj;
        body.iv = 6 + nj;
        if (joint.type == urdf::Joint::PRISMATIC) {
            body.kind = JointKind::Prismatic;
        } else if (axis.isApprox(Eigen::Vector3d::UnitX(), 1e-15)) {
            body.kind = JointKind::RevoluteX;
        } else if (axis.isApprox(Eigen::Vector3d::UnitY(), 1e-15)) {
            body.kind = JointKind::RevoluteY;
        } else if (axis.isApprox(Eigen::Vector3d::UnitZ(), 1e-15)) {
            body.kind = JointKind::RevoluteZ;
        } else {
            body.kind = JointKind::Revolute;
        }
        m_.bodies.push_back(body);
        accumulators_.emplace_back();
        const int index = m_.num_bodies() - 1;

        Joint info;
        info.name = joint.name;
        info.type = joint.type == urdf::Joint::PRISMATIC ? "prismatic"
                    : joint.type == urdf::Joint::CONTINUOUS ? "continuous"
                                                             : "revolute";
        info.body = index;
        info.iq = body.iq;
        info.iv = body.iv;
        constexpr double inf = std::numeric_limits<double>::infinity();
        info.lower = -inf;
        info.upper = inf;
        if (joint.limits) {
            if (std::isnan(joint.limits->lower) || std::isnan(joint.limits->upper) ||
                std::isnan(joint.limits->velocity) || std::isnan(joint.limits->effort))
                throw FormatError(m_.source, "joint '" + joint.name + "' has a NaN <limit>");
            info.velocity = joint.limits->velocity;
            info.effort = joint.limits->effort;
            if (joint.type != urdf::Joint::CONTINUOUS) {
                info.lower = joint.limits->lower;
                info.upper = joint.limits->upper;
            }
        }
        if (joint.mimic)
            m_.warnings.push_back("joint '" + joint.name + "': <mimic> ignored (joint is independent)");
        m_.joints.push_back(info);
        m_.nq = 7 + m_.num_joints();
        m_.nv = 6 + m_.num_joints();
        return index;
    }

    void add_inertia(const urdf::Link& link, int body, const SE3& body_M_link) {
        if (!link.inertial) {
            m_.warnings.push_back("link '" + link.name + "' has no <inertial>: zero mass");
            return;
        }
        const urdf::Inertial& in = *link.inertial;
        if (!std::isfinite(in.mass) || in.mass < 0.0 || in.mass > kMaxMass)
            throw FormatError(m_.source, "link '" + link.name + "' has a negative, huge or non-finite mass");
        Eigen::Matrix3d inertia;
        inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
        if (!inertia.allFinite() || inertia.cwiseAbs().maxCoeff() > kMaxMass || !finite(in.origin))
            throw FormatError(m_.source, "link '" + link.name + "' has a huge or non-finite inertia");
        const SE3 body_M_com = body_M_link * to_se3(in.origin);
        const Eigen::Matrix3d inertia_body = body_M_com.R * inertia * body_M_com.R.transpose();
        const Eigen::Vector3d c = body_M_com.p;
        // Parallel-axis theorem: I_origin = I_com + m (|c|^2 1 - c c^T).
        Accumulator& acc = accumulators_[static_cast<std::size_t>(body)];
        acc.mass += in.mass;
        acc.first += in.mass * c;
        acc.second += inertia_body + in.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    }

    void finish_inertias() {
        for (std::size_t i = 0; i < m_.bodies.size(); ++i) {
            const Accumulator& acc = accumulators_[i];
            SpatialInertia& inertia = m_.bodies[i].inertia;
            inertia.mass = acc.mass;
            inertia.com = acc.mass > 0.0 ? Eigen::Vector3d(acc.first / acc.mass) : Eigen::Vector3d::Zero();
            const Eigen::Vector3d& c = inertia.com;
            inertia.inertia_com =
                acc.second - acc.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
        }
        m_.subtree_mass.assign(m_.bodies.size(), 0.0);
        for (int i = m_.num_bodies() - 1; i >= 0; --i) {
            const auto ui = static_cast<std::size_t>(i);
            m_.subtree_mass[ui] += m_.bodies[ui].inertia.mass;
            if (m_.bodies[ui].parent >= 0)
                m_.subtree_mass[static_cast<std::size_t>(m_.bodies[ui].parent)] += m_.subtree_mass[ui];
        }
        m_.total_mass = m_.subtree_mass.empty() ? 0.0 : m_.subtree_mass[0];
    }

    void add_visuals(const urdf::Link& link, int frame) {
        for (const urdf::VisualSharedPtr& visual : link.visual_array) {
            if (!visual || !visual->geometry || visual->geometry->type != urdf::Geometry::MESH) continue;
            const auto& mesh = static_cast<const urdf::Mesh&>(*visual->geometry);
            VisualMesh out;
            out.link = link.name;
            out.frame = frame;
            out.uri = mesh.filename;
            out.origin = to_se3(visual->origin);
            out.scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
            if (!finite(visual->origin) || !out.scale.allFinite() || out.scale.cwiseAbs().maxCoeff() > kMaxLength)
                throw FormatError(m_.source, "link '" + link.name + "' has a visual with a non-finite origin or scale");
            out.path = resolve_mesh(mesh.filename);
            if (out.path.empty())
                m_.warnings.push_back("link '" + link.name + "': mesh '" + mesh.filename + "' not found");
            m_.meshes.push_back(out);
        }
    }

    // <collision> elements kept as written; a missing mesh is a warning (the link then has no proxy).
    void add_collisions(const urdf::Link& link, int frame) {
        for (const urdf::CollisionSharedPtr& collision : link.collision_array) {
            if (!collision || !collision->geometry) continue;
            CollisionGeometry out;
            out.link = link.name;
            out.frame = frame;
            out.origin = to_se3(collision->origin);
            const urdf::Geometry& g = *collision->geometry;
            switch (g.type) {
                case urdf::Geometry::BOX: {
                    const auto& box = static_cast<const urdf::Box&>(g);
                    out.kind = CollisionGeometry::Kind::Box;
                    out.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
                    break;
                }
                case urdf::Geometry::CYLINDER: {
                    const auto& cylinder = static_cast<const urdf::Cylinder&>(g);
                    out.kind = CollisionGeometry::Kind::Cylinder;
                    out.size = Eigen::Vector3d(cylinder.radius, cylinder.length, 0.0);
                    break;
                }
                case urdf::Geometry::SPHERE:
                    out.kind = CollisionGeometry::Kind::Sphere;
                    out.size = Eigen::Vector3d(static_cast<const urdf::Sphere&>(g).radius, 0.0, 0.0);
                    break;
                case urdf::Geometry::MESH: {
                    const auto& mesh = static_cast<const urdf::Mesh&>(g);
                    out.kind = CollisionGeometry::Kind::Mesh;
                    out.uri = mesh.filename;
                    out.scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
                    out.path = resolve_mesh(mesh.filename);
                    if (out.path.empty())
                        m_.warnings.push_back("link '" + link.name + "': collision mesh '" + mesh.filename +
                                              "' not found");
                    break;
                }
                default:
                    continue;
            }
            const double biggest = std::max(out.size.cwiseAbs().maxCoeff(), out.scale.cwiseAbs().maxCoeff());
            if (!finite(collision->origin) || !out.size.allFinite() || !out.scale.allFinite() ||
                (out.size.array() < 0.0).any() || biggest > kMaxLength)
                throw FormatError(m_.source, "link '" + link.name +
                                                 "' has a collision with a non-finite, negative or huge origin or size");
            m_.collisions.push_back(out);
        }
    }

    // package://NAME/rest -> DIR/rest for a search path DIR named NAME, or DIR/NAME/rest.
    std::string resolve_mesh(const std::string& uri) const {
        std::error_code ec;
        const auto exists = [&ec](const fs::path& p) { return fs::is_regular_file(p, ec); };
        const std::string package = "package://";
        const std::string file = "file://";
        if (uri.rfind(package, 0) == 0) {
            const std::string rest = uri.substr(package.size());
            const std::size_t slash = rest.find('/');
            if (slash == std::string::npos) return "";
            const std::string name = rest.substr(0, slash);
            const std::string inside = rest.substr(slash + 1);
            for (const std::string& dir : options_.package_paths) {
                fs::path d(dir);
                if (d.filename().empty()) d = d.parent_path();  // "dir/" -> "dir"
                if (d.filename() == name && exists(d / inside)) return (d / inside).string();
                if (exists(d / name / inside)) return (d / name / inside).string();
            }
            return "";
        }
        fs::path p = uri.rfind(file, 0) == 0 ? fs::path(uri.substr(file.size())) : fs::path(uri);
        if (p.is_relative()) p = fs::path(base_dir_) / p;
        return exists(p) ? p.lexically_normal().string() : "";
    }

    RobotModel& m_;
    std::string base_dir_;
    const UrdfOptions& options_;
    std::unordered_map<std::string, std::size_t> file_rank_;  // joint name -> position in the file
    std::size_t unranked_ = 0;                                 // rank of joints the scan missed
    std::vector<Accumulator> accumulators_;
};

int find_by_name(const auto& items, const std::string& name) {
    for (std::size_t i = 0; i < items.size(); ++i)
        if (items[i].name == name) return static_cast<int>(i);
    return -1;
}

}  // namespace

int RobotModel::find_frame(const std::string& frame_name) const { return find_by_name(frames, frame_name); }
int RobotModel::find_joint(const std::string& joint_name) const { return find_by_name(joints, joint_name); }

int RobotModel::frame_index(const std::string& frame_name) const {
    const int i = find_frame(frame_name);
    if (i < 0) throw FormatError(source, "unknown frame '" + frame_name + "'");
    return i;
}

int RobotModel::joint_index(const std::string& joint_name) const {
    const int i = find_joint(joint_name);
    if (i < 0) throw FormatError(source, "unknown joint '" + joint_name + "'");
    return i;
}

RobotModel load_urdf_string(const std::string& xml, const std::string& source, const std::string& base_dir,
                            const UrdfOptions& options) {
    const ParsedUrdf parsed = parse_urdf(xml, source);
    if (const std::vector<std::string> problems = problems_of(parsed); !problems.empty())
        throw FormatError(source, problems.front() +
                                      (problems.size() == 1 ? std::string()
                                                            : " (and " + std::to_string(problems.size() - 1) +
                                                                  " more problems: mimic robot inspect lists them)"));
    const urdf::ModelInterface* urdf = parsed.model.get();
    RobotModel model;
    model.name = urdf->getName();
    model.source = source;
    TreeBuilder builder(model, base_dir, options, joint_names_in_file_order(xml));
    builder.build(*urdf);
    return model;
}

RobotModel load_urdf_file(const std::string& path, const UrdfOptions& options) {
    const fs::path dir = fs::path(path).parent_path();
    return load_urdf_string(read_urdf_text(path), path, dir.empty() ? "." : dir.string(), options);
}

std::vector<std::string> urdf_problems(const std::string& xml, const std::string& source) {
    return problems_of(parse_urdf(xml, source));
}

std::vector<std::string> urdf_file_problems(const std::string& path) { return urdf_problems(read_urdf_text(path), path); }

}  // namespace mimic::robot
