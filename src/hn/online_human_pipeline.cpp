#include "online_human_pipeline.hpp"

#include <stdexcept>
#include <string>

namespace mimic::hn {

OnlineHumanPipeline::OnlineHumanPipeline(std::size_t marker_count, double rate_hz,
                                         const FloorCalibration& calibration, const HnBuilder& hn,
                                         const OnlineCleaningOptions& options)
    : kalman_(marker_count, rate_hz, options.gap_fill),
      lowpass_(options.low_pass_filter, rate_hz, marker_count * 3),
      low_pass_(options.low_pass),
      rotation_(calibration.rotation),
      origin_(calibration.origin),
      scale_(calibration.scale),
      hn_(hn),
      filled_(marker_count * 3),
      smooth_(marker_count * 3),
      floor_(marker_count * 3),
      predicted_(marker_count) {
    // The builder's landmarks would index the virtual points after the stream's markers, which a
    // frame of marker_count markers does not hold (with_virtual_points runs offline only).
    if (!hn.marker_set().profile.virtual_points.empty())
        throw std::invalid_argument("online pipeline: marker set '" + hn.marker_set().profile.name +
                                    "' has virtual points, which the online pipeline does not compute");
}

void OnlineHumanPipeline::reset() {
    kalman_.reset();
    lowpass_.reset();
    hn_.reset();  // the arm history; the neutral calibration stays
}

void OnlineHumanPipeline::step(std::span<const double> lab_frame, HnFrame& out) {
    if (lab_frame.size() != floor_.size())
        throw std::invalid_argument("online pipeline: frame of " + std::to_string(lab_frame.size()) +
                                    " values, expected " + std::to_string(floor_.size()));
    kalman_.step(lab_frame, filled_, predicted_);
    const double* cleaned = filled_.data();
    if (low_pass_) {
        lowpass_.step(filled_, smooth_);
        cleaned = smooth_.data();
    }
    // Floor frame, scaled: the same map as FloorCalibration::to_floor (NaN stays NaN).
    for (std::size_t i = 0; i < floor_.size(); i += 3) {
        const Eigen::Map<const Eigen::Vector3d> lab(cleaned + i);
        Eigen::Map<Eigen::Vector3d> floor(&floor_[i]);
        floor = scale_ * (rotation_ * (lab - origin_));
    }
    hn_.step(floor_.data(), out);
}

}  // namespace mimic::hn
