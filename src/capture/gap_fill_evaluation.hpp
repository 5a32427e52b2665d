// Measuring a gap filler against the truth: cut artificial gaps out of markers that were seen in
// every frame, fill them, and compare with the removed samples (the method of the gap-filling
// comparisons in biomechanics, e.g. Howarth & Callaghan, J. Biomech. 43(14), 2010).
// Used by tests/capture_gap_fill_test.cpp and tests/bench/bench_gap_fill.cpp (the table in
// docs/capture-cleaning.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "formats/marker_take.hpp"
#include "rigid_segment_fill.hpp"

namespace mimic::capture {

// One artificial gap: frames [first, first + count) of `marker`.
struct GapTrial {
    std::size_t marker = 0;
    std::size_t first = 0;
    std::size_t count = 0;
};

struct GapFillScore {
    double rms_m = 0.0;            // over the filled samples of all trials
    double max_m = 0.0;
    std::size_t samples = 0;       // filled samples compared
    std::size_t unfilled = 0;      // removed samples the filler left missing
    std::size_t trials = 0;
};

// Fills the gaps of one marker of a take (any of the *_fill_marker functions).
using MarkerFiller = std::function<void(MarkerTake& take, std::size_t marker)>;

// Markers visible in every frame of the take.
std::vector<std::size_t> fully_visible_markers(const MarkerTake& take);

// `per_marker` gaps of `gap_frames` for each marker, each with at least `margin` frames on both
// sides, placed uniformly at random over the stretches where the marker is measured: a draw whose
// gap would remove a sample the file itself filled (MarkerTake::filled, e.g. a C3D residual of 0)
// or a missing one is drawn again, since the truth there is somebody's interpolation, not a
// measurement (up to 1000 draws per trial; a marker with no such stretch gets fewer trials).
// Reproducible: std::mt19937_64 (its output is fixed by the C++ standard) mapped to a start frame
// by modulo, no implementation-defined distribution.
std::vector<GapTrial> plan_gap_trials(const MarkerTake& take, const std::vector<std::size_t>& markers,
                                      std::size_t gap_frames, std::size_t per_marker, std::size_t margin,
                                      std::uint64_t seed);

// Whether, in every frame of the trial's gap, some group holding the marker keeps at least
// `min_mates` of its other markers visible (the condition under which a rigid fill can work).
bool mates_visible_throughout(const MarkerTake& take, const GapTrial& trial, const ResolvedSegmentGroups& groups,
                              std::size_t min_mates);

// Cuts each trial's gap (one trial at a time, so it is the marker's only gap), fills it with
// `fill` and scores the filled samples against `truth`.
GapFillScore score_gap_fill(const MarkerTake& truth, const std::vector<GapTrial>& trials, const MarkerFiller& fill);

}  // namespace mimic::capture
