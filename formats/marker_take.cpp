#include "marker_take.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mimic {

MarkerTake::MarkerTake(std::vector<std::string> names, double rate_hz, std::size_t frames)
    : names_(std::move(names)),
      rate_hz_(rate_hz),
      frames_(frames),
      positions_(frames * names_.size() * 3, std::numeric_limits<double>::quiet_NaN()),
      filled_(frames * names_.size(), 0) {}

int MarkerTake::find(const std::string& name) const {
    auto it = std::find(names_.begin(), names_.end(), name);
    return it == names_.end() ? -1 : int(it - names_.begin());
}

bool MarkerTake::visible(std::size_t frame, std::size_t marker) const {
    const double* p = &positions_[index(frame, marker) * 3];
    return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

void MarkerTake::set_missing(std::size_t frame, std::size_t marker) {
    double* p = &positions_[index(frame, marker) * 3];
    p[0] = p[1] = p[2] = std::numeric_limits<double>::quiet_NaN();
}

void MarkerTake::truncate_frames(std::size_t count) {
    if (count >= frames_) return;
    frames_ = count;
    positions_.resize(frames_ * names_.size() * 3);
    filled_.resize(frames_ * names_.size());
    if (!residuals.empty()) residuals.resize(frames_ * names_.size());
    if (!camera_masks.empty()) camera_masks.resize(frames_ * names_.size());
    std::erase_if(non_finite, [&](const SampleRef& r) { return r.frame >= frames_; });
}

MarkerGapStats gap_stats(const MarkerTake& take, std::size_t marker) {
    MarkerGapStats s;
    std::size_t run = 0;
    for (std::size_t f = 0; f < take.frame_count(); ++f) {
        if (take.visible(f, marker)) {
            run = 0;
            continue;
        }
        ++s.missing_frames;
        s.longest_gap_frames = std::max(s.longest_gap_frames, ++run);
    }
    s.missing_fraction = take.frame_count() ? double(s.missing_frames) / double(take.frame_count()) : 0.0;
    return s;
}

}  // namespace mimic
