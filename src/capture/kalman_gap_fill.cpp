#include "kalman_gap_fill.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "gap_runs.hpp"

namespace mimic::capture {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool finite3(const double* p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }
}  // namespace

bool kalman_step(const ConstantAccelerationModel& model, std::size_t max_gap_frames, MarkerTrack& t,
                 const double* in, double* out) {
    const bool seen = finite3(in);
    if (seen) {
        if (!t.active) {
            // A new track: position from the sample, velocity and acceleration unknown (P0).
            t.X.setZero();
            t.X.row(0) << in[0], in[1], in[2];
            t.P = model.P0;
            t.active = true;
        } else {
            // Time update, thesis eqs. 4.6-4.7.
            t.X = model.A * t.X;
            t.P = model.A * t.P * model.A.transpose() + model.Q;
            // Measurement update, eqs. 4.9-4.11, with H = [1 0 0]: the innovation covariance is
            // the scalar P(0,0) + r and the gain is the first column of P over it.
            const Eigen::Vector3d K = t.P.col(0) / (t.P(0, 0) + model.r);
            const Eigen::RowVector3d innovation =
                Eigen::RowVector3d(in[0], in[1], in[2]) - t.X.row(0);
            t.X.noalias() += K * innovation;
            t.P -= K * t.P.row(0);
            t.P = 0.5 * (t.P + t.P.transpose()).eval();  // keep it symmetric in long takes
        }
        t.frames_unseen = 0;
        out[0] = in[0];
        out[1] = in[1];
        out[2] = in[2];
        return false;
    }
    if (t.active && t.frames_unseen < max_gap_frames) {
        t.X = model.A * t.X;
        t.P = model.A * t.P * model.A.transpose() + model.Q;
        ++t.frames_unseen;
        out[0] = t.X(0, 0);
        out[1] = t.X(0, 1);
        out[2] = t.X(0, 2);
        return true;
    }
    t.active = false;  // the prediction is no longer worth anything: wait for a measurement
    out[0] = out[1] = out[2] = kNaN;
    return false;
}

KalmanGapFiller::KalmanGapFiller(std::size_t marker_count, double rate_hz, const KalmanGapFillOptions& options)
    : model_(make_constant_acceleration_model(rate_hz, options.model)),
      max_gap_frames_(frames_for(options.max_gap_s, rate_hz)),
      tracks_(marker_count) {}

void KalmanGapFiller::step(std::span<const double> frame_in, std::span<double> frame_out,
                           std::span<std::uint8_t> predicted) {
    const std::size_t n = tracks_.size();
    if (frame_in.size() != n * 3 || frame_out.size() != n * 3 || predicted.size() != n)
        throw std::invalid_argument("KalmanGapFiller::step: frame sizes do not match the marker count");
    for (std::size_t m = 0; m < n; ++m)
        predicted[m] = kalman_step(model_, max_gap_frames_, tracks_[m], &frame_in[m * 3], &frame_out[m * 3]) ? 1 : 0;
}

void KalmanGapFiller::reset() {
    for (auto& t : tracks_) t = MarkerTrack{};
}

std::size_t kalman_fill_marker(MarkerTake& take, std::size_t marker, const KalmanGapFillOptions& options) {
    if (find_gaps(take, marker).empty()) return 0;
    const auto model = make_constant_acceleration_model(take.rate_hz(), options.model);
    const std::size_t max_gap = frames_for(options.max_gap_s, take.rate_hz());
    MarkerTrack track;
    std::size_t filled = 0;
    for (std::size_t f = 0; f < take.frame_count(); ++f) {
        double* p = take.at(f, marker).data();
        const double in[3] = {p[0], p[1], p[2]};
        if (kalman_step(model, max_gap, track, in, p)) {
            take.mark_filled(f, marker);
            ++filled;
        }
    }
    return filled;
}

std::size_t kalman_fill(MarkerTake& take, const KalmanGapFillOptions& options) {
    std::size_t filled = 0;
    for (std::size_t m = 0; m < take.marker_count(); ++m) filled += kalman_fill_marker(take, m, options);
    return filled;
}

}  // namespace mimic::capture
