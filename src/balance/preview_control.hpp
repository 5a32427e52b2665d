// The CoM from the ZMP reference by Kajita's preview servo on the cart-table model (Kajita et al.,
// "Biped walking pattern generation by using preview control of zero-moment point", ICRA 2003;
// thesis 5.1.3.1; REFERENCE section 6). Per axis, jerk input u, sampling T:
//   x(k+1) = A x(k) + B u(k),  p(k) = C x(k),  x = (c, ċ, c̈)
//   A = [[1, T, T²/2], [0, 1, T], [0, 0, 1]],  B = [T³/6, T²/2, T]ᵀ,  C = [1, 0, −z_c/g]
//   u(k) = −G_i Σ_{i≤k} e(i) − G_x x(k) − Σ_{j=1..N} G_p(j) p_ref(k+j),  e = p − p_ref.
// Gains from the error-augmented system (Katayama et al. 1985, as used by Kajita 2003):
//   Ã = [[1, CA], [0, A]], B̃ = [CB; B], Q̃ = diag(Q, 0, 0, 0), R; P the stabilising solution of
//   the discrete algebraic Riccati equation P = ÃᵀPÃ − ÃᵀPB̃ (R + B̃ᵀPB̃)⁻¹ B̃ᵀPÃ + Q̃,
//   [G_i G_x] = (R + B̃ᵀPB̃)⁻¹ B̃ᵀPÃ, Ã_c = Ã − B̃ [G_i G_x], X_1 = −Ã_cᵀ P Ĩ (Ĩ = [1 0 0 0]ᵀ),
//   G_p(1) = −G_i, G_p(j) = (R + B̃ᵀPB̃)⁻¹ B̃ᵀ X_{j−1}, X_j = Ã_cᵀ X_{j−1}.
// P is solved once per take by the structured doubling algorithm (Chu, Fan, Lin 2005: quadratic
// convergence, about a dozen 4x4 steps) to a relative change below 1e-13, then polished by
// Newton (Hewer) steps, each an exact 16-unknown Stein solve, until it changes by < 1e-14: at
// R = 1e-6 the doubling alone stops about 6e-6 off (its I + GH is ill-conditioned).
//
// Defaults (REFERENCE section 6, checked in hrpsys-base and jrl-walkgen): Q = 1, R = 1e-6, preview
// 1.6 s, g = 9.80665; z_c from the robot's half-sitting posture (HRP-2 about 0.814 m).
// Sampling: T = the capture's frame period divided by the smallest whole number that brings it
// to 5 ms or below (60 Hz: 4 substeps of 4.17 ms; 120 Hz: 2; 100 Hz: 2 of 5 ms). The lab value
// is 5 ms; a whole division keeps every frame on the control grid, so no output is interpolated.
// The reference between frames is linear. Offline the preview sees to the end of the take, the
// reference padded with its last value; the state starts at rest at initial_com (default: the
// first reference).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace mimic::balance {

struct PreviewOptions {
    double com_height_m = 0.814;   // z_c
    double gravity = 9.80665;
    double q = 1.0;                // Q on the ZMP error
    double r = 1e-6;               // R on the jerk increment
    double preview_s = 1.6;
    double max_period_s = 0.005;   // the control period is the frame period / substeps <= this
};

struct PreviewGains {
    double period_s = 0.0;         // T
    Eigen::Matrix3d A;
    Eigen::Vector3d B;
    Eigen::RowVector3d C;
    Eigen::Matrix4d P;             // the DARE solution of the augmented system
    double gi = 0.0;               // G_i
    Eigen::RowVector3d gx;         // G_x
    std::vector<double> gp;        // G_p(1) .. G_p(N), N = round(preview_s / T)
    int iterations = 0;            // doubling steps taken
};

// The stabilising solution of P = AᵀPA − AᵀPB (R + BᵀPB)⁻¹ BᵀPA + Q by the structured doubling
// algorithm and Newton polishing; `iterations` (optional) receives the number of steps of both.
Eigen::Matrix4d solve_dare_doubling(const Eigen::Matrix4d& A, const Eigen::Vector4d& B, const Eigen::Matrix4d& Q,
                                    double R, int* iterations = nullptr);

// The gains for a control period T.
PreviewGains preview_gains(double period_s, const PreviewOptions& options = {});

// Substeps per frame: the smallest whole number n with frame_period / n <= max_period (>= 1).
std::size_t preview_substeps(double frame_period_s, double max_period_s);

// Per frame of one take, both axes.
struct ComTrajectory {
    std::vector<Eigen::Vector2d> com, velocity, acceleration;  // m, m/s, m/s²
    std::vector<Eigen::Vector2d> zmp;                          // the cart-table ZMP c − (z_c/g) c̈
};

// The CoM of the whole take from the per-frame ZMP reference at rate_hz. `gains`: from
// preview_gains(frame period / preview_substeps(...)) — pass them to reuse across takes at the
// same rate, or nullptr to compute them here.
ComTrajectory preview_com(const std::vector<Eigen::Vector2d>& zmp_ref, double rate_hz,
                          const PreviewOptions& options = {}, const Eigen::Vector2d* initial_com = nullptr,
                          const PreviewGains* gains = nullptr);

}  // namespace mimic::balance
