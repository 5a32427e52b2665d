// A second bridge for the rigid fill's weighted average: the marker's track relative to its mates'
// centroid (a frame that moves with the segment but does not turn with it), bridged by the same
// marker-intercorrelation regression (local_track_regression.hpp) on its neighbours' and mates'
// tracks in that frame.
//
// Why: the rigid fill's bridges (rigid_segment_fill.hpp) express the marker in the mates' frame,
// whose rotation comes from a fit to three or four skin markers a few centimetres apart; the
// mates slide on the skin too, so that rotation drifts, and a drift of a few milliradians at a
// 10-20 cm lever arm is millimetres at the marker, slowly varying across a long gap. The centroid
// is the mean of the mates (their sliding averages out) and carries no rotation at all: the
// segment's turn is left to the regression, which learns it from the neighbours and the mates
// themselves as seen from the centroid (linear in them over the training window). Its errors
// therefore come from another source than the mates' frame bridges' and the 1 / (validation
// error)^2 average gains from it: on the issue-3 study it cuts the rigid fill's slow drift by
// 0.01-0.08 mm at every gap length on both takes (docs/capture-cleaning.md).
// Gløersen & Federolf (PLoS ONE 11(3) e0152616, 2016) regress in the lab frame; the lab frame is
// this one without the centroid, and it gains less (CMU about the same, Plug-in Gait none).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "formats/marker_take.hpp"
#include "local_track_regression.hpp"

namespace mimic::capture {

struct CentroidFrameBridge {
    Eigen::Matrix3Xd lab;           // 3 x (end - first), NaN where not bridged
    double validation_rms_m = 0.0;  // the regression's error on its pseudo-gaps
};

// The marker over frames [first, end) (a gap of it), from its track relative to the centroid of
// `mates` over the window [w0, w1) regressed on `neighbours`' tracks in the same frame. Only
// measured samples (visible, not filled) are used; frames where a mate is not measured have no
// centroid. The mates may be among the neighbours (they carry the segment's rotation).
CentroidFrameBridge bridge_in_centroid_frame(const MarkerTake& take, std::size_t marker,
                                             const std::vector<std::size_t>& mates,
                                             const std::vector<std::size_t>& neighbours, std::size_t first,
                                             std::size_t end, std::size_t w0, std::size_t w1,
                                             const LocalTrackRegressionOptions& options = {});

}  // namespace mimic::capture
