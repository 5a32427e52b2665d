// An exact offline solution of the cart-table equation p = c − (z_c/g) c̈ (REFERENCE section 6)
// on a given ZMP reference, the cross-check of the preview servo (preview_control.hpp; issue 17,
// item 4). The whole take is known, so the CoM is the solution of a boundary-value problem
// (in the spirit of Morisawa et al., ICRA 2007, who solve it for piecewise polynomials): with the
// second difference for c̈ at the frame period T,
//   c_i − (z_c/g)(c_{i+1} − 2c_i + c_{i−1})/T² = p_i,  i = 1 .. n−2,   c_0 = p_0, c_{n−1} = p_{n−1},
// a tridiagonal system, strictly diagonally dominant (1 + 2k against 2k, k = z_c/(g T²)), solved by
// the Thomas algorithm in O(n) without pivoting. Its ZMP (the same difference) equals the
// reference at every interior frame to rounding: the model's tracking error is zero by
// construction. The ends: the CoM on the reference, as a robot at rest over its ZMP starts and
// ends; velocity and acceleration by centred differences (one-sided at the ends).
//
// Which one the pipeline ships: the preview (ComMethod::preview; stepping_plan.hpp says why),
// with this one computed beside it as its check. Measured (balance_preview_control_test,
// balance_stepping_plan_test): the two CoMs differ by 1.1-1.2 mm at most on a walk-like reference
// and on the synthetic, OpenSim and CMU plans; the preview's cart-table ZMP is 0.9-3 mm RMS off a
// continuous reference (up to 0.12 m for a few frames at a step of it), this one's 1e-13 m.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "src/balance/preview_control.hpp"

namespace mimic::balance {

// One axis: the CoM c_i for the reference p_i sampled at period_s.
std::vector<double> cart_table_exact_axis(const std::vector<double>& p, double period_s, double com_height_m,
                                          double gravity = 9.80665);

// Both axes per frame; zmp = c − (z_c/g) c̈ with the differences above.
ComTrajectory cart_table_exact(const std::vector<Eigen::Vector2d>& zmp_ref, double rate_hz, double com_height_m,
                               double gravity = 9.80665);

}  // namespace mimic::balance
