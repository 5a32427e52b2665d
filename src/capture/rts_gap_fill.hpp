// Offline gap filling with the Rauch-Tung-Striebel smoother (Rauch, Tung & Striebel, "Maximum
// likelihood estimates of linear dynamic systems", AIAA J. 3(8), 1965; REFERENCE.md section 5):
// the Kalman filter of kalman_gap_fill.hpp runs forward over the take, then a backward pass
// corrects every state with what came after it, so a gap is filled from both sides. With the
// pure white-jerk model the filled curve is the minimum-jerk-energy bridge that agrees with the
// position, velocity and acceleration on both sides, all estimated from the samples near the gap;
// the default white-acceleration term (constant_acceleration_model.hpp) softens long bridges
// towards a cubic.
//
// Measured samples are kept as they are (only missing samples are written, and mark_filled).
// Gap policy (docs/capture-cleaning.md):
//   - interior gaps up to max_gap_s are filled; longer ones stay missing (NaN): a smooth bridge
//     over more than a second of human motion is a guess, not a measurement;
//   - gaps touching the start or the end of the take have one side only: the smoothed state at
//     the edge is extrapolated for at most max_edge_s, the rest stays missing.
#pragma once

#include <cstddef>

#include "constant_acceleration_model.hpp"
#include "formats/marker_take.hpp"

namespace mimic::capture {

struct RtsGapFillOptions {
    ConstantAccelerationOptions model;
    double max_gap_s = 1.0;
    // Constant-acceleration extrapolation error grows as t^2 (about 1 cm after 0.1 s for a typical
    // limb marker), so only a short stretch of an edge gap is filled.
    double max_edge_s = 0.1;
    // > 0: the measurement sigma of each marker is the geometric mean of this scale and the noise
    // of its own track (estimate_measurement_sigma), at least min_measurement_sigma_m;
    // 0: model.measurement_sigma_m. The sigma sets how much the smoother trusts the samples at the
    // gap edges against the model: a noisier track (CMU 02_05: 0.09 mm) wants smoother edges, a
    // clean one (the Plug-in Gait trial: 0.003 mm) stiffer ones, and a truly noisy one (1 mm) about
    // its noise. The geometric mean follows all three (docs/capture-cleaning.md has the sweep).
    double measurement_sigma_scale_m = 5e-3;
    double min_measurement_sigma_m = 1e-5;
};

// Fills every marker; returns the number of samples filled.
std::size_t rts_fill(MarkerTake& take, const RtsGapFillOptions& options = {});
std::size_t rts_fill_marker(MarkerTake& take, std::size_t marker, const RtsGapFillOptions& options = {});

}  // namespace mimic::capture
