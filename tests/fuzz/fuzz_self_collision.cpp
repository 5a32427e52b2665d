// Fuzz target: a robot built from the input bytes (a chain of up to 8 links, each with up to 3
// collision primitives of any kind, size and origin, including zero and huge sizes), its
// SelfCollisionChecker at the zero posture, then check() at postures from the input. Every result
// must be finite and consistent (colliding == depth > 0 == a named pair); a crash, hang or NaN is a bug.
// CollisionDistance on the same pairs: finite distances, unit normals, distance = n . (b - a), and
// a finite Jacobian row for every active pair.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "formats/format_error.hpp"
#include "src/collision/collision_distance.hpp"
#include "src/collision/self_collision.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/frame_jacobian.hpp"

namespace {

struct Bytes {
    const std::uint8_t* p;
    std::size_t n;
    std::uint8_t next() { return n ? (--n, *p++) : 0; }
    // A length in [0, 0.5] m, with exact zero and tiny values reachable.
    double length() {
        const int b = next();
        return b < 8 ? b * 1e-9 : (b - 8) / 494.0;
    }
    double signed_length() { return length() * (next() & 1 ? -1.0 : 1.0); }
    double angle() { return (next() - 128) / 40.0; }
};

std::string geometry(Bytes& in) {
    switch (in.next() % 3) {
        case 0:
            return "<box size=\"" + std::to_string(in.length()) + " " + std::to_string(in.length()) + " " +
                   std::to_string(in.length()) + "\"/>";
        case 1:
            return "<cylinder radius=\"" + std::to_string(in.length()) + "\" length=\"" + std::to_string(in.length()) +
                   "\"/>";
        default:
            return "<sphere radius=\"" + std::to_string(in.length()) + "\"/>";
    }
}

std::string origin(Bytes& in) {
    return "<origin xyz=\"" + std::to_string(in.signed_length()) + " " + std::to_string(in.signed_length()) + " " +
           std::to_string(in.signed_length()) + "\" rpy=\"" + std::to_string(in.angle()) + " " +
           std::to_string(in.angle()) + " " + std::to_string(in.angle()) + "\"/>";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
    using namespace mimic;
    Bytes in{bytes, size};
    const int links = 1 + in.next() % 8;
    std::string xml = "<robot name=\"fuzz\">";
    for (int l = 0; l < links; ++l) {
        xml += "<link name=\"l" + std::to_string(l) + "\">";
        const int shapes = in.next() % 4;
        for (int s = 0; s < shapes; ++s) xml += "<collision>" + origin(in) + "<geometry>" + geometry(in) + "</geometry></collision>";
        xml += "</link>";
        if (l > 0) {
            const bool fixed = in.next() % 4 == 0;
            xml += "<joint name=\"j" + std::to_string(l) + "\" type=\"" + (fixed ? "fixed" : "revolute") +
                   "\"><parent link=\"l" + std::to_string(in.next() % l) + "\"/><child link=\"l" + std::to_string(l) +
                   "\"/>" + origin(in) + "<axis xyz=\"" + std::to_string(in.next() % 3 == 0) + " " +
                   std::to_string(in.next() % 2) + " 1\"/><limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>";
        }
    }
    xml += "</robot>";
    robot::RobotModel model;
    try {
        model = robot::load_urdf_string(xml, "fuzz.urdf");
    } catch (const FormatError&) {
        return 0;
    }
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq);
    q[3] = 1.0;
    collision::SelfCollisionChecker checker(model, q, collision::SelfCollisionOptions{in.length() * 0.1});
    robot::RobotData data(model);
    collision::CollisionDistance distances(checker, collision::CollisionDistanceOptions{0.01 + in.length()});
    Eigen::RowVectorXd row(model.nv);
    for (int posture = 0; posture < 4; ++posture) {
        for (int i = 7; i < model.nq; ++i) q[i] = in.angle();
        robot::forward_kinematics(model, data, q);
        const collision::SelfCollisionResult& r = checker.check(data);
        if (!std::isfinite(r.max_depth_m) || r.max_depth_m < 0.0) std::abort();
        if (r.colliding != (r.max_depth_m > 0.0) || r.colliding != !r.link_a.empty()) std::abort();
        if (r.pairs_in_contact < 0 || (r.colliding && r.pairs_in_contact == 0)) std::abort();
        if (r.max_depth_m > 10.0) std::abort();  // deeper than any two of these shapes can overlap
        robot::compute_joint_jacobians(model, data);
        for (const collision::PairDistance& p : distances.compute(data)) {
            if (!std::isfinite(p.distance) || p.distance >= distances.activation_m() || p.distance < -10.0) std::abort();
            if (std::abs(p.normal.norm() - 1.0) > 1e-9) std::abort();
            if (std::abs(p.normal.dot(p.point_b - p.point_a) - p.distance) > 1e-9) std::abort();
            collision::CollisionDistance::jacobian_row(model, data, p, row);
            if (!row.allFinite()) std::abort();
        }
    }
    return 0;
}
