// Synthetic marker takes for the capture-cleaning tests: known trajectories (so the truth is
// exact) with the frequency content of human motion (0.5-3 Hz, a few decimetres) and optional
// measurement noise.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "formats/marker_take.hpp"

namespace mimic::test {

// Marker m at time t: a smooth 3D curve, different for every marker.
inline Eigen::Vector3d smooth_motion(std::size_t m, double t) {
    const double w = 2.0 * std::numbers::pi;
    const double k = double(m);
    return {0.3 * std::sin(w * (0.7 + 0.1 * k) * t + k) + 0.05 * std::sin(w * 2.3 * t + 2 * k),
            0.2 * std::cos(w * (1.1 + 0.05 * k) * t + 0.5 * k) + 0.03 * std::sin(w * 3.1 * t),
            1.0 + 0.1 * std::sin(w * (0.5 + 0.2 * k) * t + 3 * k)};
}

// `markers` markers following smooth_motion, sampled at rate_hz, with Gaussian noise of sigma
// metres per coordinate (fixed seed).
inline MarkerTake smooth_take(std::size_t markers, double rate_hz, std::size_t frames, double noise_sigma = 0.0,
                              std::uint64_t seed = 7) {
    std::vector<std::string> names;
    for (std::size_t m = 0; m < markers; ++m) {
        std::string name = std::to_string(m);  // not "M" + ...: g++ 12 -Wrestrict false positive
        names.push_back(name.insert(0, 1, 'M'));
    }
    MarkerTake take(names, rate_hz, frames);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, noise_sigma > 0 ? noise_sigma : 1.0);
    for (std::size_t f = 0; f < frames; ++f)
        for (std::size_t m = 0; m < markers; ++m) {
            Eigen::Vector3d p = smooth_motion(m, double(f) / rate_hz);
            if (noise_sigma > 0) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
            take.at(f, m) = p;
        }
    return take;
}

}  // namespace mimic::test
