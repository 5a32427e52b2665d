#include "constant_acceleration_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mimic::capture {

namespace {
void require_positive(double value, const char* what) {
    if (!std::isfinite(value) || value <= 0.0)
        throw std::invalid_argument(std::string("constant-acceleration model: ") + what +
                                    " must be a finite number > 0, got " + std::to_string(value));
}
}  // namespace

ConstantAccelerationModel make_constant_acceleration_model(double rate_hz,
                                                           const ConstantAccelerationOptions& o) {
    require_positive(rate_hz, "frame rate (Hz)");
    require_positive(o.jerk_psd, "jerk spectral density (m^2/s^5)");
    require_positive(o.measurement_sigma_m, "measurement sigma (m)");
    if (!std::isfinite(o.acceleration_psd) || o.acceleration_psd < 0.0)
        throw std::invalid_argument("constant-acceleration model: acceleration spectral density (m^2/s^3) must be "
                                    "a finite number >= 0, got " + std::to_string(o.acceleration_psd));
    require_positive(o.initial_velocity_sigma, "initial velocity sigma (m/s)");
    require_positive(o.initial_acceleration_sigma, "initial acceleration sigma (m/s^2)");

    ConstantAccelerationModel m;
    const double T = 1.0 / rate_hz;
    const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
    m.dt = T;
    // Thesis eq. 4.12: p += v T + a T^2/2, v += a T, a constant.
    m.A << 1.0, T, T2 / 2.0,
           0.0, 1.0, T,
           0.0, 0.0, 1.0;
    // Bar-Shalom et al. 2001, eq. 6.2.3-8 (white jerk integrated over one sample).
    m.Q << T5 / 20.0, T4 / 8.0, T3 / 6.0,
           T4 / 8.0,  T3 / 3.0, T2 / 2.0,
           T3 / 6.0,  T2 / 2.0, T;
    m.Q *= o.jerk_psd;
    // Plus white acceleration entering the velocity (Bar-Shalom et al. 2001, section 6.2.2,
    // eq. 6.2.2-12, the continuous white-noise acceleration model) when acceleration_psd > 0.
    Eigen::Matrix3d Q_acceleration = Eigen::Matrix3d::Zero();
    Q_acceleration.topLeftCorner<2, 2>() << T3 / 3.0, T2 / 2.0, T2 / 2.0, T;
    m.Q += o.acceleration_psd * Q_acceleration;
    m.r = o.measurement_sigma_m * o.measurement_sigma_m;
    m.P0 = Eigen::Vector3d(m.r, o.initial_velocity_sigma * o.initial_velocity_sigma,
                           o.initial_acceleration_sigma * o.initial_acceleration_sigma)
               .asDiagonal();
    return m;
}

}  // namespace mimic::capture
