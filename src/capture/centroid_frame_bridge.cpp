#include "centroid_frame_bridge.hpp"

#include <algorithm>
#include <limits>

#include "gap_runs.hpp"

namespace mimic::capture {

CentroidFrameBridge bridge_in_centroid_frame(const MarkerTake& take, std::size_t marker,
                                             const std::vector<std::size_t>& mates,
                                             const std::vector<std::size_t>& neighbours, std::size_t first,
                                             std::size_t end, std::size_t w0, std::size_t w1,
                                             const LocalTrackRegressionOptions& options) {
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    auto measured = [&](std::size_t f, std::size_t m) { return capture::measured(take, f, m); };
    w1 = std::min(w1, take.frame_count());
    w0 = std::min(w0, w1);
    first = std::clamp(first, w0, w1);
    end = std::clamp(end, first, w1);
    const std::size_t n = w1 - w0;
    CentroidFrameBridge out;
    out.lab.setConstant(3, Eigen::Index(end - first), kNaN);
    if (mates.empty()) return out;
    // The mates' centroid per window frame (NaN where one is not measured), and every track
    // relative to it.
    Eigen::Matrix3Xd centre = Eigen::Matrix3Xd::Constant(3, Eigen::Index(n), kNaN);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t f = w0 + i;
        if (!std::all_of(mates.begin(), mates.end(), [&](std::size_t m) { return measured(f, m); })) continue;
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        for (std::size_t m : mates) c += take.at(f, m);
        centre.col(Eigen::Index(i)) = c / double(mates.size());
    }
    LocalTracks tracks;
    tracks.target.setConstant(3, Eigen::Index(n), kNaN);
    tracks.neighbours.assign(neighbours.size(), tracks.target);
    for (std::size_t i = 0; i < n; ++i) {
        const auto c = Eigen::Index(i);
        if (!centre.col(c).allFinite()) continue;
        const std::size_t f = w0 + i;
        if (measured(f, marker)) tracks.target.col(c) = take.at(f, marker) - centre.col(c);
        for (std::size_t k = 0; k < neighbours.size(); ++k)
            if (measured(f, neighbours[k])) tracks.neighbours[k].col(c) = take.at(f, neighbours[k]) - centre.col(c);
    }
    const LocalTrackBridge bridge = bridge_local_track_by_regression(tracks, first - w0, end - w0, options);
    out.validation_rms_m = bridge.validation_rms_m;
    for (std::size_t f = first; f < end; ++f) {
        const auto i = Eigen::Index(f - first);
        const auto c = Eigen::Index(f - w0);
        if (bridge.fill.col(i).allFinite() && centre.col(c).allFinite()) out.lab.col(i) = bridge.fill.col(i) + centre.col(c);
    }
    return out;
}

}  // namespace mimic::capture
