#include "src/retarget/robot_map_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "formats/format_error.hpp"
#include "src/collision/mesh_capsule.hpp"
#include "src/robot/configuration.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/robot_data.hpp"

namespace mimic::retarget {

namespace {

using Eigen::Vector3d;
using robot::RobotModel;
using robot::SE3;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kSnapCos = 0.98480775301220806;  // cos 10 deg: a link axis within 10 deg is meant
constexpr double kKneeBend = 0.45;                // rad; G1's and H1's built-in postures bend 0.42, 0.52
constexpr double kSoleBand = 0.01;                // m above the lowest point that still bears on the floor
constexpr double kHeadShare = 0.13;               // of the height: a human head is about an eighth

std::string vec(const Vector3d& v) {
    char b[96];
    auto clean = [](double x) { return std::abs(x) < 5e-4 ? 0.0 : x; };
    std::snprintf(b, sizeof b, "[%.3g, %.3g, %.3g]", clean(v.x()), clean(v.y()), clean(v.z()));
    return b;
}

std::string num(double v, const char* format = "%.3g") {
    char b[32];
    // Below half a millimetre (or milliradian) is rounding noise: "0", not "-0.000" or "3e-18".
    std::snprintf(b, sizeof b, format, std::abs(v) < 5e-4 ? 0.0 : v);
    return b;
}

// A link axis when `d` (unit) lies within 10 deg of one, else `d` itself: a robot drawn with x
// forward keeps [1, 0, 0] instead of a direction bent by a posture's few degrees.
Vector3d snap(const Vector3d& d) {
    Eigen::Index i = 0;
    d.cwiseAbs().maxCoeff(&i);
    if (std::abs(d[i]) < kSnapCos) return d.normalized();
    Vector3d a = Vector3d::Zero();
    a[i] = d[i] > 0 ? 1.0 : -1.0;
    return a;
}

// How close the directions are to link axes: 1 per direction on an axis, down to 1/sqrt(3).
double axis_fit(const Eigen::Matrix3d& R, const Vector3d& a, const Vector3d& b) {
    return (R.transpose() * a).cwiseAbs().maxCoeff() + (R.transpose() * b).cwiseAbs().maxCoeff();
}

// World points of the shapes on one body at the current placements.
class Shapes {
public:
    Shapes(const RobotModel& model, const robot::RobotData& data) : m_(model), data_(data) {}

    // Collision shapes (visual meshes when the body has none): what touches the floor. With
    // `lowest`, a sphere gives only its lowest point along `up`: a contact sphere touches the floor
    // there, its sides do not.
    std::vector<Vector3d> points(int body, bool lowest = false, const Vector3d& up = Vector3d::UnitZ()) {
        std::vector<Vector3d> out = collision_points(body, lowest, up);
        return out.empty() ? visual_points(body) : out;
    }
    // Visual meshes (collision shapes when the body has none): the shape a person sees, for the
    // head's top and a forearm's end, which collision proxies round off or shorten (H1's forearm
    // cylinder stops 0.17 m out, its mesh at 0.27 m).
    std::vector<Vector3d> visible_points(int body) {
        std::vector<Vector3d> out = visual_points(body);
        return out.empty() ? collision_points(body, false, Vector3d::UnitZ()) : out;
    }

private:
    std::vector<Vector3d> collision_points(int body, bool lowest, const Vector3d& up) {
        std::vector<Vector3d> out;
        for (const auto& c : m_.collisions) {
            if (m_.frames[std::size_t(c.frame)].body != body) continue;
            const SE3 T = data_.oMf[std::size_t(c.frame)] * c.origin;
            using Kind = robot::CollisionGeometry::Kind;
            switch (c.kind) {
                case Kind::Box:
                    for (int k = 0; k < 8; ++k) {
                        const Vector3d s((k & 1) ? 0.5 : -0.5, (k & 2) ? 0.5 : -0.5, (k & 4) ? 0.5 : -0.5);
                        out.push_back(T.act(s.cwiseProduct(c.size)));
                    }
                    break;
                case Kind::Sphere:
                    if (lowest) {
                        out.push_back(T.p - c.size.x() * up);
                    } else {
                        for (int k = 0; k < 3; ++k) {
                            out.push_back(T.p + c.size.x() * T.R.col(k));
                            out.push_back(T.p - c.size.x() * T.R.col(k));
                        }
                    }
                    break;
                case Kind::Cylinder:
                    for (int k = 0; k < 16; ++k) {
                        const double a = 2.0 * std::numbers::pi * (k % 8) / 8.0;
                        const Vector3d local(c.size.x() * std::cos(a), c.size.x() * std::sin(a),
                                             (k < 8 ? -0.5 : 0.5) * c.size.y());
                        out.push_back(T.act(local));
                    }
                    break;
                case Kind::Mesh:
                    for (const Vector3d& v : mesh(c.path, c.scale)) out.push_back(T.act(v));
                    break;
            }
        }
        return out;
    }

    std::vector<Vector3d> visual_points(int body) {
        std::vector<Vector3d> out;
        for (const auto& v : m_.meshes) {
            if (m_.frames[std::size_t(v.frame)].body != body) continue;
            const SE3 T = data_.oMf[std::size_t(v.frame)] * v.origin;
            for (const Vector3d& p : mesh(v.path, v.scale)) out.push_back(T.act(p));
        }
        return out;
    }

    // A mesh that cannot be read counts as none: the fit then falls back as for a body without
    // shapes, and the URDF loader has already warned about the file.
    const std::vector<Vector3d>& mesh(const std::string& path, const Vector3d& scale) {
        const std::string key = path + "|" + vec(scale);
        auto it = cache_.find(key);
        if (it != cache_.end()) return it->second;
        std::vector<Vector3d> vertices;
        if (!path.empty()) {
            try {
                vertices = collision::load_mesh_vertices(path, scale);
            } catch (const FormatError&) {
                vertices.clear();
            }
        }
        return cache_.emplace(key, std::move(vertices)).first->second;
    }

    const RobotModel& m_;
    const robot::RobotData& data_;
    std::map<std::string, std::vector<Vector3d>> cache_;
};

bool has_word(const std::string& name, const std::string& word) {
    const auto words = robot::link_name_words(name);
    return std::find(words.begin(), words.end(), word) != words.end();
}

class Fitter {
public:
    Fitter(robot::RobotMapGuess& guess, const RobotModel& model, const robot::UrdfSummary& urdf)
        : g_(guess), map_(guess.map), m_(model), urdf_(urdf), data_(model), q_(robot::neutral_configuration(model)) {}

    MapFit run() {
        robot::forward_kinematics(m_, data_, q_);
        robot_frame();
        // Everything but the posture is fixed to a link, so it is read at q = 0, where the robot
        // stands straight (the height is defined standing straight); the posture comes last.
        Shapes shapes(m_, data_);
        const double sole_left = fit_foot(shapes, "left_foot", map_.left_foot);
        const double sole_right = fit_foot(shapes, "right_foot", map_.right_foot);
        fit_head_and_height(shapes, 0.5 * (sole_left + sole_right));
        fit_forward("waist", map_.waist);
        fit_forward("chest", map_.chest);
        fit_forward("head", map_.head);
        fit_wrist(shapes, "left_wrist", map_.left_wrist, g_.left_wrist_at_arm_end);
        fit_wrist(shapes, "right_wrist", map_.right_wrist, g_.right_wrist_at_arm_end);
        fit_step_limits();
        for (const bool left : {true, false}) bend_knee(left);
        std::sort(map_.posture.begin(), map_.posture.end());
        return std::move(fit_);
    }

private:
    const SE3& frame(const std::string& name) const { return data_.oMf[std::size_t(m_.frame_index(name))]; }
    int body_of(const std::string& name) const { return m_.frames[std::size_t(m_.frame_index(name))].body; }
    [[noreturn]] void fail(const std::string& what) const {
        throw FormatError(urdf_.file, "cannot guess the robot map: " + what);
    }
    void correct(const std::string& key, const std::string& from, const std::string& to, const std::string& why) {
        fit_.corrections.push_back(key + " " + from + " -> " + to + " (" + why + ")");
    }

    // Up from the feet to the head, left from the right foot to the left, forward = left x up.
    void robot_frame() {
        const Vector3d lf = frame(map_.left_foot.link).p, rf = frame(map_.right_foot.link).p;
        const Vector3d mid = 0.5 * (lf + rf);
        Vector3d top = frame(map_.head.link).p;
        if ((top - mid).norm() < 0.1) top = frame(map_.chest.link).p;
        if ((top - mid).norm() < 0.1) fail("the head and chest links are at the feet: no up direction");
        up_ = (top - mid).normalized();
        // The floor's normal is the feet's: the head need not sit straight above them (H1's torso
        // origin leans 2 deg forward of its ankles), and a sole measured along a leaning up tilts.
        // The foot links' axis nearest the estimate, when within 20 deg of it.
        Vector3d feet_up = Vector3d::Zero();
        for (const auto* foot : {&map_.left_foot.link, &map_.right_foot.link}) {
            const Eigen::Matrix3d& R = frame(*foot).R;
            const Vector3d local = R.transpose() * up_;
            Eigen::Index i = 0;
            local.cwiseAbs().maxCoeff(&i);
            feet_up += (local[i] > 0 ? 1.0 : -1.0) * R.col(i);
        }
        if (feet_up.norm() > 1e-6 && feet_up.normalized().dot(up_) > std::cos(20 * kDeg)) up_ = feet_up.normalized();
        left_ = lf - rf;
        left_ -= left_.dot(up_) * up_;
        if (left_.norm() < 0.02) fail("the feet are at the same place: no left direction");
        left_.normalize();
        forward_ = left_.cross(up_);
        fit_.lines.push_back("robot frame at q = 0: forward " + vec(forward_) + ", left " + vec(left_) + ", up " +
                             vec(up_) + " (feet to head, right foot to left)");
    }

    // The leg's joints from the waist down to the foot body, topmost first.
    std::vector<int> leg_joints(const std::string& foot_link) const {
        std::vector<char> above_waist(m_.bodies.size(), 0);
        for (int b = body_of(map_.waist.link); b >= 0; b = m_.bodies[std::size_t(b)].parent) above_waist[std::size_t(b)] = 1;
        std::vector<int> joints;
        for (int b = body_of(foot_link); b > 0 && !above_waist[std::size_t(b)]; b = m_.bodies[std::size_t(b)].parent)
            joints.insert(joints.begin(), b - 1);
        return joints;
    }

    // Knees bent with the ankle kept under the hip and the sole parallel to the floor: a robot
    // standing with straight knees has no height left to follow a performer who lowers the pelvis.
    // With the hip, knee and ankle pitch axes along left, thigh a and shank b: the thigh turns
    // forward by phi, the shank back by theta - phi, a sin(phi) = b sin(theta - phi), and the ankle
    // turns back what the two turned.
    void bend_knee(bool is_left) {
        const std::string side = is_left ? "left" : "right";
        const robot::FootElement& foot = is_left ? map_.left_foot : map_.right_foot;
        std::vector<int> pitch;
        std::vector<double> sign;
        for (const int j : leg_joints(foot.link)) {
            const robot::Body& body = m_.bodies[std::size_t(m_.joints[std::size_t(j)].body)];
            if (body.kind == robot::JointKind::Prismatic) continue;
            const double c = (data_.oMi[std::size_t(j + 1)].R * body.axis).dot(left_);
            if (std::abs(c) < std::cos(20 * kDeg)) continue;
            pitch.push_back(j);
            sign.push_back(c > 0 ? 1.0 : -1.0);
        }
        if (pitch.size() < 3) {
            fit_.lines.push_back("posture: " + side + " leg has " + std::to_string(pitch.size()) +
                                 " pitch joints, not hip, knee and ankle: standing at q = 0");
            return;
        }
        auto origin = [&](std::size_t k) { return data_.oMi[std::size_t(pitch[k] + 1)].p; };
        const std::size_t hip = 0, ankle = pitch.size() - 1;
        std::size_t knee = 1;
        for (std::size_t k = 1; k < ankle; ++k) {
            const auto spread = [&](std::size_t i) {
                return std::min((origin(i) - origin(hip)).norm(), (origin(i) - origin(ankle)).norm());
            };
            if (has_word(m_.joints[std::size_t(pitch[k])].name, "knee") || spread(k) > spread(knee) + 1e-6) knee = k;
            if (has_word(m_.joints[std::size_t(pitch[k])].name, "knee")) break;
        }
        const double a = (origin(knee) - origin(hip)).norm(), b = (origin(ankle) - origin(knee)).norm();
        const double phi = std::atan2(b * std::sin(kKneeBend), a + b * std::cos(kKneeBend));
        const std::pair<std::size_t, double> angles[] = {{hip, -phi}, {knee, kKneeBend}, {ankle, phi - kKneeBend}};
        std::vector<std::pair<std::string, double>> set;
        for (const auto& [k, world_angle] : angles) {
            const robot::Joint& jt = m_.joints[std::size_t(pitch[k])];
            const double value = world_angle * sign[k];
            if (jt.type != "continuous" && (value < jt.lower || value > jt.upper)) {
                fit_.lines.push_back("posture: " + side + " " + jt.name + " cannot reach " + num(value) +
                                     " rad (range [" + num(jt.lower) + ", " + num(jt.upper) + "]): standing at q = 0");
                return;
            }
            set.emplace_back(jt.name, value);
        }
        std::string text;
        for (const auto& [name, value] : set) {
            map_.posture.emplace_back(name, value);
            text += (text.empty() ? "" : ", ") + name + " " + num(value);
        }
        fit_.lines.push_back("posture: " + side + " knee bent " + num(kKneeBend) + " rad, sole flat (" + text + ")");
    }

    // Returns the sole plane's height along up.
    double fit_foot(Shapes& shapes, const std::string& element, robot::FootElement& foot) {
        const int body = body_of(foot.link);
        const std::vector<Vector3d> pts = shapes.points(body, true, up_);
        if (pts.empty()) fail(element + ": the body of '" + foot.link + "' has no collision or visual geometry for a sole");
        double low = std::numeric_limits<double>::infinity();
        for (const auto& p : pts) low = std::min(low, p.dot(up_));
        // The sole frame: the map's sole frame when the names gave one, else the foot link moved
        // down to the sole plane (axes those of the foot link).
        const SE3& F = frame(foot.link);
        SE3 S = F;
        if (foot.sole.frame.empty()) {
            S.p = F.p - (F.p.dot(up_) - low) * up_;
            foot.sole.offset = F.R.transpose() * (S.p - F.p);
        } else {
            S = frame(foot.sole.frame);
        }
        Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
        Vector3d centroid = Vector3d::Zero();
        int n = 0;
        Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
        for (const auto& p : pts) {
            if (p.dot(up_) > low + kSoleBand) continue;
            const Eigen::Vector2d l = (S.R.transpose() * (p - S.p)).head<2>();
            lo = lo.cwiseMin(l), hi = hi.cwiseMax(l);
            centroid += p, ++n;
        }
        centroid /= n;
        for (const auto& p : pts) {
            if (p.dot(up_) > low + kSoleBand) continue;
            const Eigen::Vector2d h((p - centroid).dot(forward_), (p - centroid).dot(left_));
            cov += h * h.transpose();
        }
        foot.sole.length = std::clamp(hi.x() - lo.x(), 0.01, 1.0);
        foot.sole.width = std::clamp(hi.y() - lo.y(), 0.01, 1.0);
        foot.sole.center = 0.5 * (lo + hi);
        const double tilt = std::acos(std::clamp(S.R.col(2).dot(up_), -1.0, 1.0)) / kDeg;
        std::string line = element + ": '" + foot.link + "', sole " + num(foot.sole.length, "%.2f") + " x " +
                           num(foot.sole.width, "%.2f") + " m centred at [" + num(foot.sole.center.x(), "%.3f") + ", " +
                           num(foot.sole.center.y(), "%.3f") + "], " +
                           (foot.sole.frame.empty() ? "origin " + vec(foot.sole.offset) + " under the ankle"
                                                    : "frame '" + foot.sole.frame + "'") +
                           " (its lowest " + (has_collision(body) ? "collision" : "visual") + " geometry)";
        if (tilt > 10) line += "; its z axis is " + num(tilt, "%.0f") + " deg from up, the rectangle tilts with it";
        fit_.lines.push_back(line);
        // The toes: the sole's long axis, pointing away from the ankle (which sits over the heel).
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
        Eigen::Vector2d u = eig.eigenvectors().col(1);
        Vector3d toes = u.x() * forward_ + u.y() * left_;
        const Vector3d ankle = data_.oMi[std::size_t(body)].p;
        if ((centroid - ankle).dot(toes) < 0) toes = -toes;
        const double off = std::acos(std::clamp(toes.dot(forward_), -1.0, 1.0)) / kDeg;
        if (eig.eigenvalues()(1) > 2.0 * eig.eigenvalues()(0) && off > 30)
            fit_.lines.push_back("  " + element + ": its toes point " + num(off, "%.0f") +
                                 " deg from the forward direction of the feet and head: check the foot");
        return low;
    }

    bool has_collision(int body) const {
        return std::any_of(m_.collisions.begin(), m_.collisions.end(),
                           [&](const auto& c) { return m_.frames[std::size_t(c.frame)].body == body; });
    }

    void fit_head_and_height(Shapes& shapes, double sole) {
        const int body = body_of(map_.head.link);
        const std::vector<Vector3d> pts = shapes.visible_points(body);
        const SE3& H = frame(map_.head.link);
        double top = H.p.dot(up_);
        for (const auto& p : pts) top = std::max(top, p.dot(up_));
        map_.height = std::clamp(top - sole, 0.3, 4.0);
        fit_.lines.push_back("height: " + num(map_.height, "%.3f") + " m (sole to the top of the " +
                             (pts.empty() ? "origin" : "geometry") + " of '" + m_.bodies[std::size_t(body)].name + "')");
        if (pts.empty()) return;
        // The head's centre: the middle of what lies in the top eighth of the height, in the robot's
        // own axes (a box around a skull, not around a torso below it).
        Vector3d lo = Vector3d::Constant(INFINITY), hi = Vector3d::Constant(-INFINITY);
        for (const auto& p : pts) {
            if (p.dot(up_) < top - kHeadShare * map_.height) continue;
            const Vector3d r(p.dot(forward_), p.dot(left_), p.dot(up_));
            lo = lo.cwiseMin(r), hi = hi.cwiseMax(r);
        }
        const Vector3d c = 0.5 * (lo + hi);
        const Vector3d centre = c.x() * forward_ + c.y() * left_ + c.z() * up_;
        map_.head.offset = H.R.transpose() * (centre - H.p);
        fit_.lines.push_back("head: '" + map_.head.link + "', point " + vec(map_.head.offset) +
                             " (centre of its geometry in the top " + num(kHeadShare * map_.height, "%.2f") + " m)");
    }

    void fit_forward(const std::string& element, robot::BodyElement& e) {
        const Vector3d before = e.forward;
        e.forward = snap(frame(e.link).R.transpose() * forward_);
        fit_.lines.push_back(element + ": '" + e.link + "', forward " + vec(e.forward));
        if (!e.forward.isApprox(before, 1e-9)) correct(element + ".forward", vec(before), vec(e.forward), "the robot's forward in that link");
    }

    void fit_wrist(Shapes& shapes, const std::string& element, robot::WristElement& wrist, bool arm_end) {
        const std::string guessed_link = wrist.link;
        const int body = body_of(wrist.link);
        // The arm above the wrist: the bodies up to (not including) the chest's chain.
        std::vector<char> chest_chain(m_.bodies.size(), 0);
        for (int b = body_of(map_.chest.link); b >= 0; b = m_.bodies[std::size_t(b)].parent) chest_chain[std::size_t(b)] = 1;
        std::vector<int> arm;  // wrist body first
        for (int b = body; b > 0 && !chest_chain[std::size_t(b)]; b = m_.bodies[std::size_t(b)].parent) arm.push_back(b);
        if (arm.empty()) fail(element + ": '" + wrist.link + "' is on the chest, not on an arm");
        Vector3d s = data_.oMi[std::size_t(arm.back())].p;
        Vector3d w, e;
        if (arm_end) {
            // No hand: the wrist is along the last arm link, 0.8 of its geometry's reach from its
            // joint (H1's forearm ends 0.27 m out, its wrist 0.22 m).
            e = data_.oMi[std::size_t(body)].p;
            const std::vector<Vector3d> pts = shapes.visible_points(body);
            if (pts.empty()) fail(element + ": '" + wrist.link + "' ends the arm and has no geometry to find the wrist on");
            Vector3d mean = Vector3d::Zero();
            for (const auto& p : pts) mean += p;
            mean /= double(pts.size());
            const Eigen::Matrix3d& R = frame(wrist.link).R;
            const Vector3d dir = R * snap(R.transpose() * (mean - e).normalized());
            double reach = 0;
            for (const auto& p : pts) reach = std::max(reach, (p - e).dot(dir));
            w = e + 0.8 * reach * dir;
        } else {
            w = frame(wrist.link).act(wrist.offset);
            e = s;
            bool named = false;
            for (const int b : arm) {
                if (b != body && has_word(m_.bodies[std::size_t(b)].name, "elbow")) {
                    e = data_.oMi[std::size_t(b)].p;
                    named = true;
                    break;
                }
            }
            // Without an elbow by name: the arm's joint furthest from the shoulder-wrist line, when
            // it is off that line; an arm straight at q = 0 (HRP-2's) keeps e = s, the forearm
            // then along the whole arm.
            if (!named) {
                const Vector3d line = (w - s).normalized();
                double best = 0.02 * (w - s).norm();
                for (const int b : arm) {
                    const Vector3d d = data_.oMi[std::size_t(b)].p - s;
                    const double off = (d - d.dot(line) * line).norm();
                    if (off > best && (data_.oMi[std::size_t(b)].p - w).norm() > 0.02) best = off, e = data_.oMi[std::size_t(b)].p;
                }
            }
        }
        if ((w - e).norm() < 0.02) fail(element + ": the wrist point is at the elbow, no forearm direction");
        s = upper_arm_end(arm, e, s);
        const Vector3d V = (w - e).normalized();
        Vector3d N = (s - e).cross(s - w);
        const bool bent = N.norm() > 0.1 * (s - e).norm() * (s - w).norm();
        N = bent ? N.normalized() : Vector3d(forward_.cross(s - w).normalized());
        N = (N - N.dot(V) * V).normalized();
        if (bent) open_elbow(element, arm, s, e, w);
        // The frame fixed to the wrist's body whose axes fit the arm best; the name's choice unless
        // another fits clearly better.
        int best = m_.frame_index(wrist.link);
        double best_fit = axis_fit(frame(wrist.link).R, V, N);
        for (std::size_t f = 0; f < m_.frames.size(); ++f) {
            if (m_.frames[f].body != body) continue;
            const double fit = axis_fit(data_.oMf[f].R, V, N);
            if (fit > best_fit + 0.05) best = int(f), best_fit = fit;
        }
        if (m_.frames[std::size_t(best)].name != guessed_link) {
            wrist.link = m_.frames[std::size_t(best)].name;
            correct(element + ".link", "'" + guessed_link + "'", "'" + wrist.link + "'",
                    "a frame on the same body whose axes fit the forearm and the arm plane");
        }
        const SE3& W = data_.oMf[std::size_t(best)];
        const Vector3d offset_before = wrist.offset, forearm_before = wrist.forearm, normal_before = wrist.arm_normal;
        wrist.offset = W.R.transpose() * (w - W.p);
        if (wrist.offset.norm() < 1e-9) wrist.offset.setZero();
        wrist.forearm = snap(W.R.transpose() * V);
        wrist.arm_normal = snap(W.R.transpose() * N);
        wrist.arm_normal = (wrist.arm_normal - wrist.arm_normal.dot(wrist.forearm) * wrist.forearm).normalized();
        fit_.lines.push_back(element + ": '" + wrist.link + "'" + (arm_end ? ", point " + vec(wrist.offset) : "") +
                             ", forearm " + vec(wrist.forearm) + ", arm normal " + vec(wrist.arm_normal) + " (" +
                             (bent ? "shoulder-elbow-wrist plane" : "straight arm: forward x arm") + ")");
        if (!wrist.forearm.isApprox(forearm_before, 1e-9))
            correct(element + ".forearm", vec(forearm_before), vec(wrist.forearm), "elbow to wrist");
        if (!wrist.arm_normal.isApprox(normal_before, 1e-9))
            correct(element + ".arm_normal", vec(normal_before), vec(wrist.arm_normal), "the arm plane");
        if (arm_end && !wrist.offset.isApprox(offset_before, 1e-9))
            correct(element + ".offset", vec(offset_before), vec(wrist.offset), "along the last arm link");
    }

    // A performer stands with the arms hanging, elbows bent about 30 deg; G1 and H1 hold theirs at
    // 90 deg at q = 0. Starting there, the warm-started IK has to unfold the arm through the first
    // frames and can settle on another branch. The elbow: the arm's joint at e turning about the
    // arm-plane normal; its angle scanned over its range (the rotation of w about the axis through
    // e) for the bend nearest 30 deg, the smallest such angle.
    void open_elbow(const std::string& element, const std::vector<int>& arm, const Vector3d& s, const Vector3d& e,
                    const Vector3d& w) {
        auto bend = [&](const Vector3d& wrist) {
            const double c = (s - e).normalized().dot((wrist - e).normalized());
            return std::numbers::pi - std::acos(std::clamp(c, -1.0, 1.0));
        };
        constexpr double kTarget = 30 * kDeg;
        if (bend(w) < 45 * kDeg) return;
        const Vector3d n = (s - e).cross(w - e).normalized();
        for (const int b : arm) {
            const robot::Body& body = m_.bodies[std::size_t(b)];
            if (body.kind == robot::JointKind::Prismatic || (data_.oMi[std::size_t(b)].p - e).norm() > 0.01) continue;
            const Vector3d axis = data_.oMi[std::size_t(b)].R * body.axis;
            if (std::abs(axis.dot(n)) < std::cos(20 * kDeg)) continue;
            const robot::Joint& jt = m_.joints[std::size_t(b - 1)];
            const double lo = std::max(jt.lower, -std::numbers::pi), hi = std::min(jt.upper, std::numbers::pi);
            double best = 0, best_err = std::abs(bend(w) - kTarget);
            for (double t = lo; t <= hi; t += 0.005) {
                const double err = std::abs(bend(e + Eigen::AngleAxisd(t, axis) * (w - e)) - kTarget);
                if (err < best_err - 1e-3 || (err < best_err + 1e-3 && std::abs(t) < std::abs(best))) best = t, best_err = err;
            }
            if (best == 0) return;
            map_.posture.emplace_back(jt.name, best);
            fit_.lines.push_back("posture: " + element + " elbow " + jt.name + " " + num(best) + " rad: bent " +
                                 num(bend(e + Eigen::AngleAxisd(best, axis) * (w - e)) / kDeg, "%.0f") + " deg, not " +
                                 num(bend(w) / kDeg, "%.0f") + " deg as at q = 0");
            return;
        }
    }

    // The shoulder end of the upper arm: the last joint origin above the elbow of the straight run
    // from it (path within 1% of the distance). G1's shoulder yaw and roll joints lie along the
    // upper arm, its pitch joint 4 cm medial: the arm plane through that one tilts 14 deg.
    Vector3d upper_arm_end(const std::vector<int>& arm, const Vector3d& e, const Vector3d& top) const {
        std::vector<Vector3d> above;
        bool past = false;
        for (const int b : arm) {
            const Vector3d p = data_.oMi[std::size_t(b)].p;
            if (!past) {
                past = (p - e).norm() < 1e-6;
                continue;
            }
            if (above.empty() ? (p - e).norm() > 1e-6 : (p - above.back()).norm() > 1e-6) above.push_back(p);
        }
        Vector3d s = top;
        double path = 0;
        Vector3d prev = e;
        for (const Vector3d& p : above) {
            path += (p - prev).norm();
            prev = p;
            if (path > 1.01 * (p - e).norm()) break;
            s = p;
        }
        return (s - e).norm() > 0.02 ? s : top;
    }

    // Limits a person of the robot's proportions keeps to when stepping: G1's and H1's hand-written
    // maps come to 0.42 and 0.15 leg lengths for a step and a lift, and 0.6 and 1.6 times the
    // standing distance between the feet for the narrowest and widest stance.
    void fit_step_limits() {
        const Vector3d lf = frame(map_.left_foot.link).p, rf = frame(map_.right_foot.link).p;
        const double leg = (frame(map_.waist.link).p - 0.5 * (lf + rf)).dot(up_);
        const double apart = (lf - rf).dot(left_);
        robot::StepLimits& s = map_.step_limits;
        s.max_length = std::clamp(0.42 * leg, 0.0, 2.0);
        s.max_height = std::clamp(0.15 * leg, 0.0, 2.0);
        s.max_width = std::clamp(1.6 * apart, 0.0, 2.0);
        s.min_width = std::clamp(0.6 * apart, 0.0, s.max_width);
        fit_.lines.push_back("step limits: length " + num(s.max_length, "%.2f") + ", width " + num(s.min_width, "%.2f") +
                             " to " + num(s.max_width, "%.2f") + ", height " + num(s.max_height, "%.2f") +
                             " m (from the leg length " + num(leg, "%.2f") + " m and the feet " + num(apart, "%.2f") +
                             " m apart)");
    }

    robot::RobotMapGuess& g_;
    robot::RobotMap& map_;
    const RobotModel& m_;
    const robot::UrdfSummary& urdf_;
    robot::RobotData data_;
    Eigen::VectorXd q_;
    Vector3d up_ = Vector3d::UnitZ(), left_ = Vector3d::UnitY(), forward_ = Vector3d::UnitX();
    MapFit fit_;
};

}  // namespace

MapFit fit_map_to_geometry(robot::RobotMapGuess& guess, const robot::RobotModel& model, const robot::UrdfSummary& urdf) {
    return Fitter(guess, model, urdf).run();
}

}  // namespace mimic::retarget
