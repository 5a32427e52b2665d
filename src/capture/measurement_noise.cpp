#include "measurement_noise.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mimic::capture {

namespace {

// Robust sigma from |third differences| (MAD; the differences have median 0, no drift at this
// order): sigma = 1.4826 median / sqrt(20), the third difference of white noise having variance 20 sigma^2.
double sigma_from_third_differences(std::vector<double>& d3) {
    if (d3.empty()) return 0.0;
    auto mid = d3.begin() + long(d3.size() / 2);
    std::nth_element(d3.begin(), mid, d3.end());
    return 1.4826 * *mid / std::sqrt(20.0);
}

void collect_third_differences(const MarkerTake& take, std::size_t m, std::vector<double>& d3) {
    for (std::size_t f = 3; f < take.frame_count(); ++f) {
        if (!take.visible(f, m) || !take.visible(f - 1, m) || !take.visible(f - 2, m) || !take.visible(f - 3, m))
            continue;
        const Eigen::Vector3d d = take.at(f, m) - 3.0 * take.at(f - 1, m) + 3.0 * take.at(f - 2, m) - take.at(f - 3, m);
        for (int a = 0; a < 3; ++a) d3.push_back(std::abs(d[a]));
    }
}

}  // namespace

double estimate_measurement_sigma(const MarkerTake& take) {
    std::vector<double> d3;
    d3.reserve(take.frame_count() * take.marker_count() * 3);
    for (std::size_t m = 0; m < take.marker_count(); ++m) collect_third_differences(take, m, d3);
    return sigma_from_third_differences(d3);
}

double estimate_measurement_sigma(const MarkerTake& take, std::size_t marker) {
    std::vector<double> d3;
    d3.reserve(take.frame_count() * 3);
    collect_third_differences(take, marker, d3);
    return sigma_from_third_differences(d3);
}

}  // namespace mimic::capture

