// Online gap filling with a linear Kalman filter (thesis section 4.2, eqs. 4.4-4.12; REFERENCE.md
// section 5): each marker is tracked with the constant-acceleration model; a seen marker updates
// its track and is passed through unchanged, a lost marker is replaced by the track's prediction.
//
// Causal: the output of frame k depends on frames 0..k only, so the same code serves a live
// stream (KalmanGapFiller::step, no allocation) and a recorded take (kalman_fill). Measured
// samples are never altered: smoothing is the low-pass filter's job (butterworth.hpp).
//
// Bounded extrapolation: a constant-acceleration prediction drifts as t^2 from the last truth, so
// after max_gap_s without a measurement the output goes back to missing (NaN) and the track is
// dropped; the next measurement starts a fresh track.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "constant_acceleration_model.hpp"
#include "formats/marker_take.hpp"

namespace mimic::capture {

struct KalmanGapFillOptions {
    ConstantAccelerationOptions model;
    // Longest run of predicted frames, s. A constant-acceleration prediction from the past alone is
    // off by about 1 cm RMS after 0.1 s and 6 cm after 0.25 s on the real takes
    // (docs/capture-cleaning.md); longer gaps go back to missing and wait for the offline fills.
    double max_gap_s = 0.1;
};

// Track of one marker: X columns = axes (x, y, z), rows = (p, v, a); P shared by the three axes.
struct MarkerTrack {
    Eigen::Matrix3d X = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
    std::size_t frames_unseen = 0;
    bool active = false;
};

// One causal step for one marker: `in` is the measured position (NaN when lost), `out` receives
// the measurement or the prediction (NaN when there is none). Returns true when `out` is a
// prediction. `max_gap_frames` bounds the prediction.
bool kalman_step(const ConstantAccelerationModel& model, std::size_t max_gap_frames, MarkerTrack& track,
                 const double* in, double* out);

class KalmanGapFiller {
public:
    KalmanGapFiller(std::size_t marker_count, double rate_hz, const KalmanGapFillOptions& options = {});

    // frame_in, frame_out: marker_count * 3 values (marker-major, as one frame of MarkerTake);
    // predicted[m] is set to 1 where marker m was filled, else 0. No allocation.
    void step(std::span<const double> frame_in, std::span<double> frame_out,
              std::span<std::uint8_t> predicted);
    void reset();

    std::size_t marker_count() const { return tracks_.size(); }
    const MarkerTrack& track(std::size_t marker) const { return tracks_[marker]; }

private:
    ConstantAccelerationModel model_;
    std::size_t max_gap_frames_ = 0;
    std::vector<MarkerTrack> tracks_;
};

// Runs the causal filter over a recorded take (the same result as streaming it frame by frame),
// marks the predicted samples with mark_filled and returns how many were filled.
std::size_t kalman_fill(MarkerTake& take, const KalmanGapFillOptions& options = {});
std::size_t kalman_fill_marker(MarkerTake& take, std::size_t marker, const KalmanGapFillOptions& options = {});

}  // namespace mimic::capture
