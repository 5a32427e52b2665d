#include "rts_gap_fill.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <vector>

#include "gap_runs.hpp"
#include "measurement_noise.hpp"

namespace mimic::capture {

namespace {

// Buffers of one smoothing segment, reused across segments of a marker.
struct RtsBuffers {
    std::vector<Eigen::Matrix3d> Xf, Pf, Pp;  // filtered state, filtered and predicted covariance
};

Eigen::RowVector3d measured(const MarkerTake& take, std::size_t f, std::size_t m) {
    return take.at(f, m).transpose();
}

// Forward Kalman filter then backward RTS pass over frames [s0, s1] (s0 and s1 visible); on
// return b.Xf holds the smoothed states.
void smooth_segment(const MarkerTake& take, std::size_t marker, std::size_t s0, std::size_t s1,
                    const ConstantAccelerationModel& model, RtsBuffers& b) {
    const std::size_t n = s1 - s0 + 1;
    b.Xf.resize(n);
    b.Pf.resize(n);
    b.Pp.resize(n);
    const Eigen::Matrix3d& A = model.A;
    Eigen::Matrix3d X = Eigen::Matrix3d::Zero();
    X.row(0) = measured(take, s0, marker);
    Eigen::Matrix3d P = model.P0;
    b.Xf[0] = X;
    b.Pf[0] = P;
    b.Pp[0] = P;
    for (std::size_t k = 1; k < n; ++k) {
        X = A * X;                                   // thesis eq. 4.6
        P = A * P * A.transpose() + model.Q;         // eq. 4.7
        b.Pp[k] = P;
        const std::size_t f = s0 + k;
        if (take.visible(f, marker)) {               // eqs. 4.9-4.11 with H = [1 0 0]
            const Eigen::Vector3d K = P.col(0) / (P(0, 0) + model.r);
            X.noalias() += K * (measured(take, f, marker) - X.row(0));
            P -= K * P.row(0);
            P = 0.5 * (P + P.transpose()).eval();
        }
        b.Xf[k] = X;
        b.Pf[k] = P;
    }
    // Backward pass (Rauch et al. 1965): C_k = Pf_k A^T Pp_{k+1}^-1,
    // Xs_k = Xf_k + C_k (Xs_{k+1} - A Xf_k). Pp is symmetric positive definite: solve, not invert.
    for (std::size_t k = n - 1; k-- > 0;) {
        const Eigen::Matrix3d C = b.Pp[k + 1].ldlt().solve(A * b.Pf[k]).transpose();
        b.Xf[k] += C * (b.Xf[k + 1] - A * b.Xf[k]);
    }
}

void write_position(MarkerTake& take, std::size_t f, std::size_t marker, const Eigen::Matrix3d& X) {
    take.at(f, marker) = X.row(0).transpose();
    take.mark_filled(f, marker);
}

}  // namespace

std::size_t rts_fill_marker(MarkerTake& take, std::size_t marker, const RtsGapFillOptions& options) {
    const auto gaps = find_gaps(take, marker);
    if (gaps.empty() || (gaps.size() == 1 && gaps[0].count == take.frame_count())) return 0;
    ConstantAccelerationOptions model_options = options.model;
    if (options.measurement_sigma_scale_m > 0.0)
        model_options.measurement_sigma_m =
            std::max(std::sqrt(options.measurement_sigma_scale_m * estimate_measurement_sigma(take, marker)),
                     options.min_measurement_sigma_m);
    const auto model = make_constant_acceleration_model(take.rate_hz(), model_options);
    const std::size_t max_gap = frames_for(options.max_gap_s, take.rate_hz());
    const std::size_t max_edge = frames_for(options.max_edge_s, take.rate_hz());

    const std::size_t first_seen = gaps.front().at_start ? gaps.front().end() : 0;
    const std::size_t last_seen = gaps.back().at_end ? gaps.back().first - 1 : take.frame_count() - 1;

    // Segments of visible data split at the interior gaps too long to bridge.
    std::vector<std::pair<std::size_t, std::size_t>> segments;
    std::size_t s0 = first_seen;
    for (const auto& g : gaps) {
        if (!g.interior() || g.count <= max_gap) continue;
        segments.emplace_back(s0, g.first - 1);
        s0 = g.end();
    }
    segments.emplace_back(s0, last_seen);

    RtsBuffers b;
    std::size_t filled = 0;
    Eigen::Matrix3d X_first = Eigen::Matrix3d::Zero(), X_last = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < segments.size(); ++i) {
        const auto [a, z] = segments[i];
        smooth_segment(take, marker, a, z, model, b);
        for (std::size_t f = a; f <= z; ++f) {
            if (take.visible(f, marker)) continue;
            write_position(take, f, marker, b.Xf[f - a]);
            ++filled;
        }
        if (i == 0) X_first = b.Xf.front();
        if (i + 1 == segments.size()) X_last = b.Xf.back();
    }

    // Edge gaps: extrapolate the smoothed edge state for at most max_edge frames.
    // A(T)^-1 = A(-T): the constant-acceleration flow run backwards.
    const double T = model.dt;
    Eigen::Matrix3d A_inverse;
    A_inverse << 1.0, -T, T * T / 2.0, 0.0, 1.0, -T, 0.0, 0.0, 1.0;
    Eigen::Matrix3d X = X_first;
    for (std::size_t k = 1; k <= std::min(max_edge, first_seen); ++k) {
        X = A_inverse * X;
        write_position(take, first_seen - k, marker, X);
        ++filled;
    }
    X = X_last;
    for (std::size_t f = last_seen + 1; f < take.frame_count() && f - last_seen <= max_edge; ++f) {
        X = model.A * X;
        write_position(take, f, marker, X);
        ++filled;
    }
    return filled;
}

std::size_t rts_fill(MarkerTake& take, const RtsGapFillOptions& options) {
    std::size_t filled = 0;
    for (std::size_t m = 0; m < take.marker_count(); ++m) filled += rts_fill_marker(take, m, options);
    return filled;
}

}  // namespace mimic::capture
