// Bridging a gap in a marker's local track (its position in its segment mates' frame) by marker
// intercorrelation: Gløersen & Federolf, "Predicting missing marker trajectories in human motion
// data using marker intercorrelations", PLoS ONE 11(3), 2016, applied in the mates' frame.
//
// Why: a skin marker slides on its segment with the neighbouring joint's angle (the CMU elbow and
// back markers, the Plug-in Gait iliac spines), so its local track is not a straight line across a
// long gap. The markers of the adjacent segment, seen in the same local frame, encode that joint
// angle; a linear map from their local coordinates to the marker's, learnt on the take's own
// frames where all are measured, predicts the slide inside the gap. The prediction's residual at
// the two gap edges is blended out linearly, so the bridge meets the measured samples at both ends
// (with no neighbour, the map is the mean and the bridge is the straight line between the edges).
//
// How many neighbours and how much ridge regularisation are chosen by cross-validation on the
// gap's own problem: gaps of the same length cut from the training frames (never from inside the
// real gap), each bridged by a fit that leaves it out, scored against the measured samples.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace mimic::capture {

struct LocalTrackRegressionOptions {
    // Neighbour counts tried (features are 3 coordinates per neighbour, in the order given:
    // nearest first); 0 is the straight bridge.
    std::vector<std::size_t> neighbour_counts = {0, 1, 2, 3, 4, 6, 8, 12, 16};
    // Ridge weights tried, per training row, on standardised features (the intercept is free).
    std::vector<double> ridge = {1e-3, 1e-2, 1e-1, 1.0};
    // The residual at each gap edge: the median over this many measured frames next to the edge
    // (1: the edge sample itself, so the fill meets it exactly; more: a one-frame glitch at the
    // edge, as the CMU take has, is not carried into the whole fill).
    std::vector<std::size_t> edge_frames = {1, 3, 5, 9};
    // Pseudo-gaps cut from the training frames to score each setting.
    std::size_t validation_gaps = 16;
    // Edge slopes: besides the offset, the residual's slope at each edge (a quadratic fit over the
    // edge_slope_frames nearest measured frames on that side) can be carried into the gap, decaying
    // as t exp(-t / tau) with tau in frames from this list (0: no slope, the linear blend alone).
    // Every (edge_frames, tau) pair is a setting for the cross-validation, so a slope that does not
    // rehearse well on the pseudo-gaps (a long gap, a jittery track) is not used.
    std::vector<double> edge_slope_decay_frames = {0.0, 3.0, 8.0, 20.0};
    std::size_t edge_slope_frames = 5;
    // Edge offsets that relax: besides the straight blend, the edge residuals bridged as an
    // Ornstein-Uhlenbeck process of these correlation times (frames; the kriging weights of
    // local_track_regression.cpp), so in a gap longer than the residual's memory the fill returns
    // to the regression's prediction instead of carrying an edge's offset across. Each (edge_frames,
    // tau) pair is one more setting for the cross-validation. 15-480 frames (0.125-4 s at 120 Hz):
    // the study's 1 s gaps gain 0.2 mm on CMU 02_05, 0.5 s ones 0.03 mm; Plug-in Gait is
    // unchanged (docs/capture-cleaning.md).
    std::vector<double> edge_offset_decay_frames = {15.0, 30.0, 60.0, 120.0, 240.0, 480.0};

    bool operator==(const LocalTrackRegressionOptions&) const = default;
};

// One window of frames: the marker's local track and each neighbour's, 3 x frames, NaN where not
// measured. Neighbours nearest first.
struct LocalTracks {
    Eigen::Matrix3Xd target;
    std::vector<Eigen::Matrix3Xd> neighbours;
};

struct LocalTrackBridge {
    Eigen::Matrix3Xd fill;                 // 3 x gap frames, NaN where not bridged
    std::size_t neighbours = 0;            // the setting chosen
    double ridge = 0.0;
    std::size_t edge_frames = 1;
    double edge_slope_decay_frames = 0.0;  // 0: no edge slope
    double edge_offset_decay_frames = 0.0; // 0: the edge offsets blended straight
    double validation_rms_m = 0.0;         // its error on the pseudo-gaps (0: none could be cut)
    std::size_t validation_gaps = 0;
};

// Bridges target frames [first, end) (missing there). Frames of the gap where a chosen
// neighbour is missing are left NaN; a gap with one measured side holds that side's residual.
// Without any measured edge the result is all NaN.
LocalTrackBridge bridge_local_track_by_regression(const LocalTracks& tracks, std::size_t first, std::size_t end,
                                                  const LocalTrackRegressionOptions& options = {});

}  // namespace mimic::capture
