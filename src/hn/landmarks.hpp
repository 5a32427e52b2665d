// Landmark positions: the centroid of a landmark's markers in one frame (frame-major positions,
// see formats/marker_take.hpp). A landmark is seen only when all of its markers are.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mimic::hn {

// Fills `out` and returns true when every marker of `markers` is visible in `frame_positions`.
inline bool landmark_position(const double* frame_positions, const std::vector<int>& markers, Eigen::Vector3d& out) {
    if (markers.empty()) return false;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int m : markers) {
        const double* p = frame_positions + 3 * m;
        if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) return false;
        sum += Eigen::Vector3d(p[0], p[1], p[2]);
    }
    out = sum / double(markers.size());
    return true;
}

}  // namespace mimic::hn
