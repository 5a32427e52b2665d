// The marker motion model shared by the Kalman filter (online) and the RTS smoother (offline):
// per marker and axis the state is (p, v, a), driven by white jerk (thesis section 4.2, eq. 4.12;
// process noise of the continuous white-noise-jerk model, Bar-Shalom, Li & Kirubarajan,
// "Estimation with Applications to Tracking and Navigation", 2001, section 6.2.3, eq. 6.2.3-8).
//
// The three axes share A, Q, H and R, and a marker is seen or lost on all three axes at once, so
// they share the covariance P too: the state of one marker is a 3x3 matrix X whose columns are
// the axes x, y, z and whose rows are p, v, a, and one 3x3 P serves all three columns.
#pragma once

#include <Eigen/Core>

namespace mimic::capture {

struct ConstantAccelerationOptions {
    // Spectral density q of the white jerk, m^2/s^5. The acceleration of a marker then wanders by
    // sqrt(q t) in t seconds: 300 m^2/s^5 lets it change by about 8 m/s^2 in 0.2 s, the size of
    // the acceleration swings of a foot or wrist marker in walking (Winter 2009, ch. 3).
    double jerk_psd = 300.0;
    // Spectral density of a white acceleration added to the velocity, m^2/s^3 (0 = the pure
    // white-jerk model of the thesis). Over a long gap a pure jerk model trusts the acceleration at
    // the gap edges for too long (its bridge is quintic); a little white acceleration pulls long
    // bridges towards the cubic, and leaves short gaps alone. 3 m^2/s^3: see the sweep in
    // docs/capture-cleaning.md (RTS error 0.86-1.01 x the spline's on both real takes).
    double acceleration_psd = 3.0;
    // Standard deviation of one measured coordinate, m. The real takes carry far less noise than
    // this (0.09 mm CMU, 0.003 mm Plug-in Gait, estimate_measurement_sigma): 0.3 mm also absorbs
    // the model's mismatch with human motion at the gap edges (the same sweep).
    double measurement_sigma_m = 0.3e-3;
    // Prior spread of the velocity and acceleration when a track starts from a single sample:
    // wide enough to cover any human marker (about 5 m/s and 50 m/s^2 at a kicking foot).
    double initial_velocity_sigma = 3.0;
    double initial_acceleration_sigma = 30.0;
};

struct ConstantAccelerationModel {
    Eigen::Matrix3d A;  // [[1, T, T^2/2], [0, 1, T], [0, 0, 1]]
    Eigen::Matrix3d Q;  // q * [[T^5/20, T^4/8, T^3/6], [T^4/8, T^3/3, T^2/2], [T^3/6, T^2/2, T]]
                        // + q_a * [[T^3/3, T^2/2, 0], [T^2/2, T, 0], [0, 0, 0]]
    double r = 0.0;     // measurement variance, m^2 (H = [1, 0, 0])
    Eigen::Matrix3d P0; // covariance of a freshly started track
    double dt = 0.0;
};

// Throws std::invalid_argument (one line, naming the bad value) for a rate <= 0 or a negative /
// non-finite noise parameter.
ConstantAccelerationModel make_constant_acceleration_model(double rate_hz,
                                                           const ConstantAccelerationOptions& options);

}  // namespace mimic::capture
