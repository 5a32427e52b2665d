// Baseline gap fills: linear and natural cubic spline interpolation between the visible samples
// of a marker (the "spline fill" of capture suites). They are the yardsticks the Kalman, RTS and
// rigid-segment fills are measured against (docs/capture-cleaning.md).
//
// Same gap policy as the RTS fill: interior gaps up to max_gap_s are filled; longer gaps and gaps
// at the start or end of the take stay missing (interpolation has nothing to extrapolate from).
#pragma once

#include <cstddef>

#include "formats/marker_take.hpp"

namespace mimic::capture {

struct InterpolationGapFillOptions {
    double max_gap_s = 1.0;
};

// Straight line between the two visible samples around each gap.
std::size_t linear_fill(MarkerTake& take, const InterpolationGapFillOptions& options = {});
std::size_t linear_fill_marker(MarkerTake& take, std::size_t marker, const InterpolationGapFillOptions& options = {});

// The interpolating natural cubic spline (zero curvature at both ends) through every visible
// sample of the marker, evaluated at the missing frames (de Boor, "A Practical Guide to Splines",
// 1978, ch. IV; the tridiagonal system for the knot curvatures solved by the Thomas algorithm).
// Segments separated by a gap longer than max_gap_s get separate splines.
std::size_t cubic_spline_fill(MarkerTake& take, const InterpolationGapFillOptions& options = {});
std::size_t cubic_spline_fill_marker(MarkerTake& take, std::size_t marker,
                                     const InterpolationGapFillOptions& options = {});

}  // namespace mimic::capture
