// Estimating the measurement noise of a take from its own data. At 100-200 Hz the third finite
// difference of a human marker trajectory is dominated by measurement noise: the motion adds
// jerk * T^3 (under 0.1 mm for 100 m/s^3 at 120 Hz) while white noise of standard deviation sigma
// adds sqrt(1 + 9 + 9 + 1) sigma = sqrt(20) sigma. A median absolute deviation keeps marker swaps
// and spikes from inflating the estimate (Hampel 1974: sigma = 1.4826 MAD for Gaussian noise).
#pragma once

#include "formats/marker_take.hpp"

namespace mimic::capture {

// Per-coordinate noise standard deviation, m, over all markers and axes (0 when the take has no
// four consecutive visible samples).
double estimate_measurement_sigma(const MarkerTake& take);
// The same from one marker's track.
double estimate_measurement_sigma(const MarkerTake& take, std::size_t marker);

}  // namespace mimic::capture

