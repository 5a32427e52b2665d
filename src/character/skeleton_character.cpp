#include "src/character/skeleton_character.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "formats/format_error.hpp"

namespace mimic::character {

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

const char* const kSide[2] = {"left", "right"};

std::vector<int> children_of(const SkeletonTake& take, int j) {
    std::vector<int> out;
    for (std::size_t k = 0; k < take.joint_count(); ++k)
        if (take.joint(k).parent == j) out.push_back(int(k));
    return out;
}

bool descends_from(const SkeletonTake& take, int j, int ancestor) {
    for (int k = j; k >= 0; k = take.joint(std::size_t(k)).parent)
        if (k == ancestor) return true;
    return false;
}

// The joints of the roles the character needs, side 0 left and 1 right.
struct Roles {
    int waist, chest, head, head_end;
    int shoulder[2], elbow[2], wrist[2], hip[2], knee[2], ankle[2];
    explicit Roles(const hn::SkeletonMap& m)
        : waist(m[hn::SkeletonRole::pelvis]), chest(m[hn::SkeletonRole::chest]), head(m[hn::SkeletonRole::head]),
          head_end(m.head_top),
          shoulder{m[hn::SkeletonRole::left_shoulder], m[hn::SkeletonRole::right_shoulder]},
          elbow{m[hn::SkeletonRole::left_elbow], m[hn::SkeletonRole::right_elbow]},
          wrist{m[hn::SkeletonRole::left_wrist], m[hn::SkeletonRole::right_wrist]},
          hip{m[hn::SkeletonRole::left_hip], m[hn::SkeletonRole::right_hip]},
          knee{m[hn::SkeletonRole::left_knee], m[hn::SkeletonRole::right_knee]},
          ankle{m[hn::SkeletonRole::left_ankle], m[hn::SkeletonRole::right_ankle]} {}
};

// Rotation channels of a joint as axis indices, in the written order ("Zrotation Yrotation
// Xrotation" -> 2 1 0). Skeletons without channel text (FBX) get Z X Y, which spans every rotation.
std::vector<int> rotation_axes(const SkeletonJoint& joint, bool is_root) {
    std::vector<int> axes;
    std::istringstream words(joint.channels);
    std::string w;
    while (words >> w) {
        const std::string l = lower(w);
        if (l.size() == 9 && l.substr(1) == "rotation" && l[0] >= 'x' && l[0] <= 'z') axes.push_back(l[0] - 'x');
    }
    if (joint.channels.empty() && !joint.end_site && !is_root) axes = {2, 0, 1};
    return axes;
}

// "<joint>_<axis>" for every rotation channel of every joint below the root, in URDF order.
std::vector<std::string> axis_joint_names(const SkeletonTake& take) {
    std::vector<std::string> names;
    for (std::size_t j = 1; j < take.joint_count(); ++j) {
        if (take.joint(j).end_site) continue;
        for (int axis : rotation_axes(take.joint(j), false)) names.push_back(take.joint(j).name + "_" + char('x' + axis));
    }
    return names;
}

// de Leva (1996), adjusted Zatsiorsky-Seluyanov segment masses of young adult males, % of body
// mass: head + neck 6.94, trunk 43.46 (lower trunk 11.17), upper arm 2.71, forearm 1.62, hand 0.61,
// thigh 14.16, shank 4.33, foot 1.37.
std::vector<double> segment_masses(const SkeletonTake& take, const Roles& r, double total) {
    const std::size_t n = take.joint_count();
    std::vector<double> pct(n, 0.0);
    std::vector<int> spine;  // joints strictly between the root and the head
    for (int k = take.joint(std::size_t(r.head)).parent; k >= 0 && k != r.waist; k = take.joint(std::size_t(k)).parent)
        spine.push_back(k);
    for (std::size_t j = 0; j < n; ++j)
        if (!take.joint(j).end_site) pct[j] = 0.2;  // clavicles, fingers, toes, hip offsets
    pct[std::size_t(r.waist)] = 11.17;
    for (int k : spine) pct[std::size_t(k)] = 32.29 / double(spine.size());
    pct[std::size_t(r.head)] = 6.94;
    for (int s = 0; s < 2; ++s) {
        pct[std::size_t(r.shoulder[s])] = 2.71;
        pct[std::size_t(r.elbow[s])] = 1.62;
        pct[std::size_t(r.wrist[s])] = 0.61;
        pct[std::size_t(r.hip[s])] = 14.16;
        pct[std::size_t(r.knee[s])] = 4.33;
        pct[std::size_t(r.ankle[s])] = 1.37;
    }
    double sum = 0.0;
    for (double p : pct) sum += p;
    for (double& p : pct) p *= total / sum;
    return pct;
}

std::string vec(const Eigen::Vector3d& v) {
    std::ostringstream s;
    s << std::setprecision(12) << v.x() << ' ' << v.y() << ' ' << v.z();
    return s.str();
}

std::string rpy(const Eigen::Matrix3d& R) {
    // URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
    const Eigen::Vector3d a = tait_bryan_angles(R, 2, 1, 0);
    return vec(Eigen::Vector3d(a[2], a[1], a[0]));
}

void write_inertial(std::ostringstream& out, double mass, const Eigen::Vector3d& bone) {
    // A rod of radius 4 cm from the joint along `bone`; tiny links get a tiny sphere.
    const double length = bone.norm();
    const Eigen::Vector3d u = length > 1e-9 ? Eigen::Vector3d(bone / length) : Eigen::Vector3d::UnitZ();
    const double r = 0.04;
    const Eigen::Matrix3d I = mass * (length * length / 12.0 + r * r / 4.0) *
                                  (Eigen::Matrix3d::Identity() - u * u.transpose()) +
                              mass * r * r / 2.0 * u * u.transpose();
    out << std::setprecision(12) << "    <inertial><origin xyz=\"" << vec(bone / 2.0)
        << "\" rpy=\"0 0 0\"/><mass value=\"" << mass << "\"/><inertia ixx=\"" << I(0, 0) << "\" ixy=\""
        << I(0, 1) << "\" ixz=\"" << I(0, 2) << "\" iyy=\"" << I(1, 1) << "\" iyz=\"" << I(1, 2)
        << "\" izz=\"" << I(2, 2) << "\"/></inertial>\n";
}

// Axes of the map that the take's motion defines, in the link frames (character axes): a link's
// frame at frame f is C G_j(f) C^T (G_j the joint's world rotation in the file's axes), so a file
// direction v is C G_j(f)^T v in it.
struct MotionAxes {
    bool has_neutral = false;
    Eigen::Vector3d head, chest, waist;  // the links' axes along the floor's forward when standing
    bool has_elbow[2] = {false, false};
    Eigen::Vector3d elbow[2];            // the arm-plane normal in the forearm's frame
};

// The neutral axes: mean over the standing frames of the link axis along `forward` (the HN
// model's neutral calibration, hn_model.hpp, maps the markers' direction there to forward).
// The elbow axis: the arm-plane normal of the HN model (thesis eq. 3.1, N = V0 x V1 with
// V0 = unit(shoulder - elbow), V1 = unit(shoulder - wrist)) in the forearm's frame, averaged over
// the frames where the elbow is bent (|V0 x V1| above sin 10 deg, weighted by its square: the
// plane of a straight arm is undefined). For a one-axis elbow (CMU's) it is constant and is
// the elbow's own axis, 29 deg from the "elbow flexed forward" of the rest pose in CMU 01_01;
// for a three-axis elbow (Boxing_Toes) it is the mean axis.
MotionAxes motion_axes(const SkeletonTake& take, const Roles& r, const Eigen::Matrix3d& C, const CharacterOptions& o) {
    MotionAxes out;
    const std::size_t frames = take.frame_count();
    const std::size_t nb = std::min(o.neutral_begin, frames), ne = std::min(o.neutral_end, frames);
    const bool neutral = ne > nb && o.neutral_forward.norm() > 1e-9;
    const Eigen::Vector3d fwd = neutral ? Eigen::Vector3d(o.neutral_forward.normalized()) : Eigen::Vector3d::UnitX();
    Eigen::Vector3d head = Eigen::Vector3d::Zero(), chest = head, waist = head, elbow[2] = {head, head};
    double elbow_weight[2] = {0.0, 0.0};
    const double bent = std::sin(10.0 * std::numbers::pi / 180.0);
    std::vector<Eigen::Vector3d> P(take.joint_count());
    std::vector<Eigen::Quaterniond> G(take.joint_count());
    for (std::size_t f = 0; f < frames; ++f) {
        take.world_pose(f, P, G);
        auto local = [&](int j, const Eigen::Vector3d& v) -> Eigen::Vector3d {
            return C * (G[std::size_t(j)].normalized().toRotationMatrix().transpose() * v);
        };
        if (neutral && f >= nb && f < ne) {
            head += local(r.head, fwd);
            chest += local(r.chest, fwd);
            waist += local(r.waist, fwd);
        }
        for (int s = 0; s < 2; ++s) {
            const Eigen::Vector3d sh = P[std::size_t(r.shoulder[s])], el = P[std::size_t(r.elbow[s])],
                                  wr = P[std::size_t(r.wrist[s])];
            if ((sh - el).norm() < 1e-9 || (sh - wr).norm() < 1e-9) continue;
            const Eigen::Vector3d n = (sh - el).normalized().cross((sh - wr).normalized());
            const double sn = n.norm();
            if (sn < bent) continue;
            elbow[s] += sn * local(r.elbow[s], n);  // |n| sn = sn^2 weight on the unit normal
            elbow_weight[s] += sn * sn;
        }
    }
    if (neutral && head.norm() > 1e-9 && chest.norm() > 1e-9 && waist.norm() > 1e-9) {
        out.has_neutral = true;
        out.head = head.normalized(), out.chest = chest.normalized(), out.waist = waist.normalized();
    }
    for (int s = 0; s < 2; ++s)
        if (elbow_weight[s] > 0 && elbow[s].norm() > 1e-9) out.has_elbow[s] = true, out.elbow[s] = elbow[s].normalized();
    return out;
}

}  // namespace

Eigen::Vector3d tait_bryan_angles(const Eigen::Matrix3d& R, int a, int b, int c) {
    // For R = R_a(t0) R_b(t1) R_c(t2) with (a, b, c) a permutation of (0, 1, 2) and s = +1 for an
    // even (cyclic) one: sin t1 = s R(a,c), tan t0 = -s R(b,c) / R(c,c), tan t2 = -s R(a,b) / R(a,a).
    const double s = ((b - a + 3) % 3 == 1) ? 1.0 : -1.0;
    const double t1 = std::asin(std::clamp(s * R(a, c), -1.0, 1.0));
    const double t0 = std::atan2(-s * R(b, c), R(c, c));
    const double t2 = std::atan2(-s * R(a, b), R(a, a));
    return {t0, t1, t2};
}

SkeletonCharacter build_skeleton_character(const SkeletonTake& take, const CharacterOptions& options) {
    return build_skeleton_character(take, hn::map_skeleton(take), options);
}

SkeletonCharacter build_skeleton_character(const SkeletonTake& take, const hn::SkeletonMap& skeleton,
                                           const CharacterOptions& options) {
    SkeletonCharacter ch;
    ch.skeleton = skeleton;
    for (std::size_t k = 0; k < hn::kSkeletonRoleCount; ++k)
        if (skeleton.joint[k] >= 0) ch.role_joints[k] = take.joint(std::size_t(skeleton.joint[k])).name;
    const Roles r(skeleton);
    if (take.joint(std::size_t(r.waist)).parent >= 0 && take.joint(std::size_t(r.waist)).parent != 0)
        throw FormatError(take.provenance.file, "the pelvis joint '" + take.joint(std::size_t(r.waist)).name +
                                                    "' is not the root or its child: not a humanoid character");
    const std::size_t n = take.joint_count();

    // Limb scaling: the offsets of every joint below a shoulder (resp. a hip) are the arm (leg).
    std::vector<double> scale(n, 1.0);
    for (std::size_t j = 0; j < n; ++j)
        for (int s = 0; s < 2; ++s) {
            if (int(j) != r.shoulder[s] && descends_from(take, int(j), r.shoulder[s])) scale[j] = options.arm_scale;
            if (int(j) != r.hip[s] && descends_from(take, int(j), r.hip[s])) scale[j] = options.leg_scale;
        }

    // Rest pose in the file frame with the scaled offsets (rest rotations kept).
    std::vector<Eigen::Vector3d> P(n);
    std::vector<Eigen::Matrix3d> W(n);
    for (std::size_t j = 0; j < n; ++j) {
        const SkeletonJoint& jt = take.joint(j);
        const Eigen::Matrix3d Rr = jt.rest_rotation.normalized().toRotationMatrix();
        if (jt.parent < 0) {
            P[j] = Eigen::Vector3d::Zero();
            W[j] = Rr;
        } else {
            const auto p = std::size_t(jt.parent);
            P[j] = P[p] + W[p] * (scale[j] * jt.rest_offset);
            W[j] = W[p] * Rr;
        }
    }

    // C: file -> character axes (forward, left, up as rows).
    Eigen::Matrix3d& C = ch.file_to_character;
    C = skeleton.rest_axes.transpose();

    std::vector<Eigen::Vector3d> Pc(n);
    for (std::size_t j = 0; j < n; ++j) Pc[j] = C * P[j];

    // The floor: the lowest point of either foot in the rest pose.
    double floor_z = Pc[std::size_t(r.ankle[0])].z();
    for (int s = 0; s < 2; ++s) {
        double lowest = Pc[std::size_t(r.ankle[s])].z();
        for (std::size_t j = 0; j < n; ++j)
            if (descends_from(take, int(j), r.ankle[s])) lowest = std::min(lowest, Pc[j].z());
        floor_z = std::min(floor_z, lowest);
    }
    const Eigen::Vector3d head_top = r.head_end >= 0 ? Pc[std::size_t(r.head_end)]
                                                     : Eigen::Vector3d(Pc[std::size_t(r.head)] + 0.1 * Eigen::Vector3d::UnitZ());
    ch.height_m = head_top.z() - floor_z;
    if (!(ch.height_m > 0.3 && ch.height_m < 4.0))
        throw FormatError(take.provenance.file, "the rest pose is " + std::to_string(ch.height_m) +
                                                    " m tall from sole to head: not a standing humanoid in metres");

    // The links between the rotations of one joint weigh kAxisLinkMass each; the segments the rest.
    constexpr double kAxisLinkMass = 1e-4;
    std::size_t axis_links = 0;
    for (std::size_t j = 1; j < n; ++j) {
        const std::size_t axes = rotation_axes(take.joint(j), false).size();
        if (!take.joint(j).end_site && axes > 1) axis_links += axes - 1;
    }
    const std::vector<double> mass =
        segment_masses(take, r, options.total_mass_kg - kAxisLinkMass * double(axis_links));

    // Joint ranges: what the performer did in this take, widened by limit_margin_deg and always
    // containing the rest pose (the starting posture). Without limits a redundant character turns a
    // spine joint half a turn to serve a higher-priority task. (An orientation-vector task then sat
    // at 180 deg from its target, where V_t x V vanishes; src/ik/tasks.cpp now grows its error there.)
    std::vector<double> lower, upper;
    SkeletonCharacter angles_only;
    angles_only.joint_names = axis_joint_names(take);
    const Eigen::MatrixXd motion = character_motion(take, angles_only);
    {
        const double margin = options.limit_margin_deg * std::numbers::pi / 180.0;
        for (Eigen::Index c = 7; c < motion.cols(); ++c) {
            lower.push_back(std::min(0.0, motion.col(c).minCoeff()) - margin);
            upper.push_back(std::max(0.0, motion.col(c).maxCoeff()) + margin);
        }
    }

    std::ostringstream u;
    u << "<?xml version=\"1.0\"?>\n"
      << "<!-- Generated by mimic from the skeleton of " << take.provenance.file
      << " (docs/validate-character.md). Link frames are the rest-pose joint frames turned x forward, z up;\n"
      << "     masses are de Leva (1996) fractions of " << options.total_mass_kg << " kg; arm scale "
      << options.arm_scale << ", leg scale " << options.leg_scale << ". -->\n"
      << "<robot name=\"" << options.name << "\">\n";
    for (std::size_t j = 0; j < n; ++j) {
        const SkeletonJoint& jt = take.joint(j);
        if (jt.end_site) continue;
        // The bone: from the joint to the mean of its children, in the link frame.
        Eigen::Vector3d bone = Eigen::Vector3d::Zero();
        int count = 0;
        for (int k : children_of(take, int(j))) {
            bone += C * (P[std::size_t(k)] - P[j]);
            ++count;
        }
        if (count > 0) bone /= count;
        const Eigen::Matrix3d L = C * W[j] * C.transpose();  // link frame in the character world
        bone = L.transpose() * bone;
        const std::vector<int> axes = rotation_axes(jt, jt.parent < 0);
        const std::string name = jt.name;
        if (jt.parent < 0) {
            u << "  <link name=\"" << name << "\">\n";
            write_inertial(u, mass[j], bone);
            u << "  </link>\n";
            continue;
        }
        const auto p = std::size_t(jt.parent);
        const std::string parent_link = take.joint(p).name;
        const Eigen::Vector3d origin = C * (scale[j] * jt.rest_offset);
        const Eigen::Matrix3d origin_R = C * jt.rest_rotation.normalized().toRotationMatrix() * C.transpose();
        std::string previous = parent_link;
        if (axes.empty()) {
            u << "  <joint name=\"" << name << "_fixed\" type=\"fixed\"><parent link=\"" << previous
              << "\"/><child link=\"" << name << "\"/><origin xyz=\"" << vec(origin) << "\" rpy=\""
              << rpy(origin_R) << "\"/></joint>\n";
        }
        for (std::size_t a = 0; a < axes.size(); ++a) {
            const std::string jname = name + "_" + char('x' + axes[a]);
            const bool last = a + 1 == axes.size();
            const std::string child = last ? name : jname + "_link";
            const Eigen::Vector3d axis = C.col(axes[a]);
            const std::size_t index = ch.joint_names.size();
            u << "  <joint name=\"" << jname << "\" type=\"revolute\"><parent link=\"" << previous
              << "\"/><child link=\"" << child << "\"/><origin xyz=\""
              << (a == 0 ? vec(origin) : std::string("0 0 0")) << "\" rpy=\""
              << (a == 0 ? rpy(origin_R) : std::string("0 0 0")) << "\"/><axis xyz=\"" << vec(axis)
              << "\"/><limit lower=\"" << lower[index] << "\" upper=\"" << upper[index]
              << "\" effort=\"500\" velocity=\"30\"/></joint>\n";
            ch.joint_names.push_back(jname);
            if (!last) {
                u << "  <link name=\"" << child << "\">\n";
                write_inertial(u, kAxisLinkMass, Eigen::Vector3d::Zero());
                u << "  </link>\n";
            }
            previous = child;
        }
        u << "  <link name=\"" << name << "\">\n";
        write_inertial(u, mass[j], bone);
        u << "  </link>\n";
    }
    u << "</robot>\n";
    ch.urdf = u.str();

    // The map (docs/robot-map.md). Rest link frames are C W_j C^T; for BVH (W = I) they are the
    // character axes, so directions below are in world axes turned into each link's frame.
    auto in_link = [&](int j, const Eigen::Vector3d& v) -> std::vector<double> {
        const Eigen::Vector3d l = (C * W[std::size_t(j)] * C.transpose()).transpose() * v;
        return {l.x(), l.y(), l.z()};
    };
    nlohmann::json map;
    map["robot"] = options.name;
    map["notes"] = "Generated by mimic validate-character from " + take.provenance.file + ".";
    map["height"] = ch.height_m;
    const Eigen::Vector3d head_centre = (Pc[std::size_t(r.head)] + head_top) / 2.0;
    const MotionAxes axes = motion_axes(take, r, C, options);
    auto as_list = [](const Eigen::Vector3d& v) { return std::vector<double>{v.x(), v.y(), v.z()}; };
    auto forward = [&](int j, const Eigen::Vector3d& neutral) {
        return axes.has_neutral ? as_list(neutral) : in_link(j, Eigen::Vector3d::UnitX());
    };
    map["head"] = {{"link", take.joint(std::size_t(r.head)).name},
                   {"offset", in_link(r.head, head_centre - Pc[std::size_t(r.head)])},
                   {"forward", forward(r.head, axes.head)}};
    map["chest"] = {{"link", take.joint(std::size_t(r.chest)).name}, {"forward", forward(r.chest, axes.chest)}};
    map["waist"] = {{"link", take.joint(std::size_t(r.waist)).name}, {"forward", forward(r.waist, axes.waist)}};
    for (int s = 0; s < 2; ++s) {
        const Eigen::Vector3d shoulder = Pc[std::size_t(r.shoulder[s])], elbow = Pc[std::size_t(r.elbow[s])],
                              wrist = Pc[std::size_t(r.wrist[s])];
        const Eigen::Vector3d forearm = (wrist - elbow).normalized();
        // The arm-plane normal of the HN model (N = V0 x V1, V0 = shoulder - elbow, V1 = shoulder -
        // wrist) for the elbow flexed forward: flexion turns about N, so N is the same at rest.
        const Eigen::Vector3d flexed = elbow + (wrist - elbow).norm() * Eigen::Vector3d::UnitX();
        const Eigen::Vector3d flexed_normal =
            (shoulder - elbow).normalized().cross((shoulder - flexed).normalized()).normalized();
        // The take's own elbow axis when it bends the elbow, else the flexed-forward normal; in
        // world axes of the rest pose, made perpendicular to the forearm (the map requires it).
        const Eigen::Matrix3d L_elbow = C * W[std::size_t(r.elbow[s])] * C.transpose();
        Eigen::Vector3d N = axes.has_elbow[s] ? Eigen::Vector3d(L_elbow * axes.elbow[s]) : flexed_normal;
        // Its sign is the take's V0 x V1, the sign the HN model keeps for an elbow that bends (the
        // rest pose's "flexed forward" can be the other one: CMU's rest arm is turned about its
        // length, and its elbow then bends backwards in the rest frame).
        N = (N - N.dot(forearm) * forearm).normalized();
        // The wrist element rides the forearm (the elbow joint's link), not the hand: the HN wrist
        // target is the forearm's pose, R [N x V, N, V] (thesis eq. 4.14), and the arm plane
        // normal is an axis of the forearm. On the hand link the wrist's own rotation, which no
        // marker of the arm plane sees, would turn the arm normal away and leave the elbow's
        // swivel to the hand's three joints.
        map[std::string(kSide[s]) + "_wrist"] = {{"link", take.joint(std::size_t(r.elbow[s])).name},
                                                 {"offset", in_link(r.elbow[s], wrist - elbow)},
                                                 {"forearm", in_link(r.elbow[s], forearm)},
                                                 {"arm_normal", in_link(r.elbow[s], N)}};
        const Eigen::Vector3d ankle = Pc[std::size_t(r.ankle[s])];
        // The toe end: the ankle's descendant farthest forward.
        Eigen::Vector3d toe = ankle;
        for (std::size_t j = 0; j < n; ++j)
            if (descends_from(take, int(j), r.ankle[s]) && Pc[j].x() > toe.x()) toe = Pc[j];
        const double toe_length = std::max(toe.x() - ankle.x(), 0.05);
        const double foot_length = toe_length / 0.75;  // the ankle sits about a quarter from the heel
        map[std::string(kSide[s]) + "_foot"] = {
            {"link", take.joint(std::size_t(r.ankle[s])).name},
            {"sole",
             {{"offset", in_link(r.ankle[s], Eigen::Vector3d(0, 0, floor_z - ankle.z()))},
              {"length", std::clamp(foot_length, 0.05, 0.5)},
              {"width", std::clamp(0.38 * foot_length, 0.03, 0.3)},
              {"center", {(toe_length - 0.25 * foot_length) / 2.0, (toe.y() - ankle.y()) / 2.0}}}}};
    }
    map["step_limits"] = {{"max_length", 0.6}, {"max_width", 0.5}, {"min_width", 0.08}, {"max_height", 0.3}};
    // The starting posture: the take's standing posture (the middle of the neutral frames) when
    // known, else the rest pose. The posture task settles there, and the retargeting checks the
    // sign of each arm normal against the bend of the arm at the starting posture: the rest
    // pose's arm is straight or, in CMU's, bent backwards by a hair.
    map["posture"] = nlohmann::json::object();
    if (options.neutral_end > options.neutral_begin && options.neutral_begin < take.frame_count()) {
        const auto row = Eigen::Index(std::min((options.neutral_begin + options.neutral_end) / 2, take.frame_count() - 1));
        for (std::size_t k = 0; k < angles_only.joint_names.size(); ++k)
            map["posture"][angles_only.joint_names[k]] = std::remainder(motion(row, Eigen::Index(7 + k)), 2.0 * std::numbers::pi);
    }
    ch.map_json = map.dump(2);
    return ch;
}

Eigen::MatrixXd character_motion(const SkeletonTake& take, const SkeletonCharacter& character) {
    const std::size_t n = take.joint_count();
    const Eigen::Matrix3d& C = character.file_to_character;
    Eigen::MatrixXd q(Eigen::Index(take.frame_count()), Eigen::Index(7 + character.joint_names.size()));
    for (std::size_t f = 0; f < take.frame_count(); ++f) {
        const auto row = Eigen::Index(f);
        const Eigen::Vector3d p = C * take.translation(f, 0);
        const Eigen::Quaterniond base(C * take.rotation(f, 0).normalized().toRotationMatrix() * C.transpose());
        q.block<1, 3>(row, 0) = p.transpose();
        q(row, 3) = base.w();
        q(row, 4) = base.x();
        q(row, 5) = base.y();
        q(row, 6) = base.z();
        Eigen::Index col = 7;
        for (std::size_t j = 1; j < n; ++j) {
            const SkeletonJoint& jt = take.joint(j);
            if (jt.end_site) continue;
            const std::vector<int> axes = rotation_axes(jt, false);
            if (axes.empty()) continue;
            // The channels' rotation: the local rotation relative to the rest rotation.
            const Eigen::Matrix3d R = jt.rest_rotation.normalized().toRotationMatrix().transpose() *
                                      take.rotation(f, j).normalized().toRotationMatrix();
            Eigen::Vector3d angles = Eigen::Vector3d::Zero();
            if (axes.size() == 3) {
                angles = tait_bryan_angles(R, axes[0], axes[1], axes[2]);
            } else {
                // One or two channels: the angle about each axis from the rotation's log map (exact
                // for one channel, the usual approximation for two).
                const Eigen::AngleAxisd aa(R);
                for (std::size_t a = 0; a < axes.size(); ++a) angles[Eigen::Index(a)] = aa.angle() * aa.axis()[axes[a]];
            }
            for (std::size_t a = 0; a < axes.size(); ++a, ++col) {
                double v = angles[Eigen::Index(a)];
                if (f > 0) {  // unwrap: the branch nearest the previous frame
                    const double prev = q(row - 1, col);
                    v += 2.0 * std::numbers::pi * std::round((prev - v) / (2.0 * std::numbers::pi));
                }
                q(row, col) = v;
            }
        }
    }
    return q;
}

}  // namespace mimic::character
