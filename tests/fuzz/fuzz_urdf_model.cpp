// Fuzz target: URDF text -> RobotModel, then the whole per-frame path at a configuration derived
// from the input. Any input either throws FormatError or gives a model that is physically valid
// (ranges in order, no negative limit or mass: src/robot/urdf_validity.hpp) and whose kinematics
// and dynamics are finite; a crash, hang, other exception, NaN or invalid model is a bug. The
// corpus seeds one file per refused mutation (inverted limits, a zero axis, a negative mass or
// velocity, inertias that are not positive definite or break the triangle inequality, a NaN mass
// urdfdom drops) and a locked joint that must load, so the fuzzer starts at the line drawn.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "formats/format_error.hpp"
#include "src/robot/kinematics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
    using namespace mimic::robot;
    const std::string xml(reinterpret_cast<const char*>(bytes), size);
    RobotModel model;
    try {
        model = load_urdf_string(xml, "fuzz.urdf", "/nonexistent");
    } catch (const mimic::FormatError&) {
        return 0;
    }
    for (const auto& j : model.joints)
        if (j.lower > j.upper || j.velocity < 0 || j.effort < 0) std::abort();
    for (const auto& body : model.bodies)
        if (!(body.inertia.mass >= 0)) std::abort();
    if (model.num_bodies() > 500) return 0;  // keep each run short
    RobotData data(model);
    Eigen::VectorXd q = neutral_configuration(model);
    for (int i = 7; i < model.nq; ++i) q[i] = 0.3 * std::sin(static_cast<double>(i));
    const Eigen::VectorXd v = Eigen::VectorXd::Constant(model.nv, 0.5);
    const Eigen::VectorXd a = Eigen::VectorXd::Constant(model.nv, -0.5);
    forward_kinematics(model, data, q);
    compute_joint_jacobians(model, data);
    Eigen::MatrixXd J(6, model.nv), Jcom(3, model.nv);
    double sum = 0.0;
    for (int f = 0; f < static_cast<int>(model.frames.size()); ++f) {
        frame_jacobian(model, data, f, J);
        sum += J.sum() + data.oMf[static_cast<std::size_t>(f)].p.sum();
    }
    center_of_mass(model, data);
    com_jacobian(model, data, Jcom);
    sum += Jcom.sum() + data.com.sum() + rnea(model, data, q, v, a).sum();
    momentum(model, data, q, v);
    sum += data.linear_momentum.sum() + data.angular_momentum.sum();
    if (!std::isfinite(sum)) std::abort();
    return 0;
}
