#include "src/robot/urdf_validity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>
#include <urdf_model/model.h>

namespace mimic::robot {

namespace {

// Shortest text that reads back as the same double: the user compares it with the file.
std::string number(double x) {
    char buf[32];
    for (int precision = 6; precision <= 17; ++precision) {
        std::snprintf(buf, sizeof buf, "%.*g", precision, x);
        if (std::strtod(buf, nullptr) == x) break;
    }
    return buf;
}

bool finite(const urdf::Pose& p) {
    return std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(p.position.z) &&
           std::isfinite(p.rotation.x) && std::isfinite(p.rotation.y) && std::isfinite(p.rotation.z) &&
           std::isfinite(p.rotation.w);
}

void check_joint(const urdf::Joint& j, std::vector<std::string>& out) {
    const std::string who = "joint '" + j.name + "'";
    if (!finite(j.parent_to_joint_origin_transform)) out.push_back(who + ": non-finite <origin>");
    const bool moving = j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS ||
                        j.type == urdf::Joint::PRISMATIC;
    if (moving) {
        const auto& a = j.axis;
        if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(a.z))
            out.push_back(who + ": non-finite <axis>");
        else if (!(std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z) > 1e-12))  // the loader's bound for normalizing
            out.push_back(who + ": zero <axis> (" + number(a.x) + " " + number(a.y) + " " + number(a.z) +
                          "): the joint moves about no direction");
    }
    if (!moving || !j.limits) return;
    const urdf::JointLimits& l = *j.limits;
    const bool ranged = j.type != urdf::Joint::CONTINUOUS;  // a continuous joint's lower/upper are ignored
    bool all_finite = true;
    for (const auto& [value, name] : {std::pair{l.lower, "lower"}, std::pair{l.upper, "upper"},
                                      std::pair{l.velocity, "velocity"}, std::pair{l.effort, "effort"}}) {
        if (!ranged && (name[0] == 'l' || name[0] == 'u')) continue;
        if (!std::isfinite(value)) {
            out.push_back(who + ": non-finite <limit " + name + ">");
            all_finite = false;
        }
    }
    if (!all_finite) return;
    if (ranged && l.lower > l.upper)
        out.push_back(who + ": lower limit " + number(l.lower) + " is above the upper limit " + number(l.upper));
    if (l.velocity < 0) out.push_back(who + ": negative velocity limit " + number(l.velocity));
    if (l.effort < 0) out.push_back(who + ": negative effort limit " + number(l.effort));
}

void check_inertial(const std::string& link, const urdf::Inertial& in, std::vector<std::string>& out) {
    const std::string who = "link '" + link + "'";
    if (!finite(in.origin)) out.push_back(who + ": non-finite inertial <origin>");
    if (!std::isfinite(in.mass)) {
        out.push_back(who + ": non-finite mass");
        return;
    }
    if (in.mass < 0) out.push_back(who + ": negative mass " + number(in.mass) + " kg");
    const double entries[6] = {in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz};
    if (!std::all_of(std::begin(entries), std::end(entries), [](double x) { return std::isfinite(x); })) {
        out.push_back(who + ": non-finite <inertia>");
        return;
    }
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (in.mass <= 0 && I.isZero(0.0)) return;  // a frame
    const Eigen::Vector3d m = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
    const double trace = std::abs(m.sum());
    // Rounding of the eigen-decomposition (and of printed inertias) is far below 1e-9 of the trace.
    const double rounding = 1e-9 * trace;
    const std::string moments = "principal moments " + number(m[0]) + ", " + number(m[1]) + ", " + number(m[2]) +
                                " kg m^2 (ixx " + number(in.ixx) + ", ixy " + number(in.ixy) + ", ixz " +
                                number(in.ixz) + ", iyy " + number(in.iyy) + ", iyz " + number(in.iyz) + ", izz " +
                                number(in.izz) + ")";
    if (in.mass > 0 && !(m[0] > rounding)) {
        out.push_back(who + ": inertia not positive definite for mass " + number(in.mass) + " kg: " + moments);
        return;
    }
    if (in.mass <= 0 && m[0] < -rounding) {
        out.push_back(who + ": inertia with a negative principal moment: " + moments);
        return;
    }
    if (in.mass > 0 && m[0] + m[1] < m[2] - 1e-6 * trace)
        out.push_back(who + ": inertia breaks the triangle inequality (" + number(m[0]) + " + " + number(m[1]) +
                      " < " + number(m[2]) + "), which every body's moments obey: " + moments);
}

}  // namespace

std::vector<std::string> physical_problems(const urdf::ModelInterface& model) {
    std::vector<std::string> out;
    for (const auto& [name, joint] : model.joints_)
        if (joint) check_joint(*joint, out);
    for (const auto& [name, link] : model.links_)
        if (link && link->inertial) check_inertial(link->name, *link->inertial, out);
    return out;
}

}  // namespace mimic::robot
