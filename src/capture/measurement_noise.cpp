#include "measurement_noise.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mimic::capture {

double estimate_measurement_sigma(const MarkerTake& take) {
    std::vector<double> d3;
    d3.reserve(take.frame_count() * take.marker_count() * 3);
    for (std::size_t m = 0; m < take.marker_count(); ++m)
        for (std::size_t f = 3; f < take.frame_count(); ++f) {
            if (!take.visible(f, m) || !take.visible(f - 1, m) || !take.visible(f - 2, m) || !take.visible(f - 3, m))
                continue;
            const Eigen::Vector3d d = take.at(f, m) - 3.0 * take.at(f - 1, m) + 3.0 * take.at(f - 2, m) - take.at(f - 3, m);
            for (int a = 0; a < 3; ++a) d3.push_back(std::abs(d[a]));
        }
    if (d3.empty()) return 0.0;
    auto mid = d3.begin() + long(d3.size() / 2);
    std::nth_element(d3.begin(), mid, d3.end());
    // The differences have median 0 (no drift at this order), so the MAD is the median of |d|.
    return 1.4826 * *mid / std::sqrt(20.0);
}

}  // namespace mimic::capture
