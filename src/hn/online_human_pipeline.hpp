// The human side of a live stream, one frame at a time (issue 3's online path): raw lab-frame
// markers -> Kalman gap fill (kalman_gap_fill.hpp, predicts a lost marker for up to 0.1 s) ->
// causal Butterworth low-pass (butterworth.hpp) -> floor frame, scaled (floor_calibration.hpp) ->
// HN model step (hn_model.hpp). Every stage is causal, so frame k's output depends on frames
// 0..k only; the price is the low-pass lag (about 37 ms near DC at 6 Hz, N = 2) and gaps longer
// than the Kalman bound, which stay missing (the HN element then reports invalid).
//
// The floor calibration and the neutral HN calibration need a standing posture, so they are taken
// from a calibration recording (or the first seconds of the stream) before streaming starts:
// calibrate_floor() and HnBuilder::calibrate_neutral().
//
// step() does not allocate: the buffers are sized once by the constructor (budget: 5 us per frame
// of 41 markers with the HN model, tests/bench/bench_online.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "src/capture/butterworth.hpp"
#include "src/hn/floor_calibration.hpp"
#include "src/capture/kalman_gap_fill.hpp"
#include "src/hn/hn_frame.hpp"
#include "src/hn/hn_model.hpp"

namespace mimic::hn {

struct OnlineCleaningOptions {
    capture::KalmanGapFillOptions gap_fill;
    bool low_pass = true;
    capture::ButterworthOptions low_pass_filter;
};

class OnlineHumanPipeline {
public:
    // `hn` is copied (with its neutral calibration); the marker set it refers to must outlive the
    // pipeline. marker_count: markers per frame of the stream (the take's marker order).
    OnlineHumanPipeline(std::size_t marker_count, double rate_hz, const FloorCalibration& calibration,
                        const HnBuilder& hn, const OnlineCleaningOptions& options = {});

    // One frame: lab_frame holds marker_count * 3 values (x y z per marker, NaN missing). Writes
    // the HN model of the frame. Throws std::invalid_argument on a frame of the wrong size.
    void step(std::span<const double> lab_frame, HnFrame& out);
    // Start a new stream (tracks, filter state, held arm normals); the calibrations are kept.
    void reset();

    // The last frame after cleaning, in the floor frame (marker_count * 3, NaN missing), and
    // which of its markers the Kalman filter predicted.
    std::span<const double> cleaned_frame() const { return floor_; }
    std::span<const std::uint8_t> predicted() const { return predicted_; }

private:
    capture::KalmanGapFiller kalman_;
    capture::CausalButterworth lowpass_;
    bool low_pass_;
    Eigen::Matrix3d rotation_;        // lab -> floor (FloorCalibration)
    Eigen::Vector3d origin_;
    double scale_;
    HnBuilder hn_;
    std::vector<double> filled_, smooth_, floor_;
    std::vector<std::uint8_t> predicted_;
};

}  // namespace mimic::hn
