#include "src/eval/feet_fixed_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace mimic::eval {

namespace {

// Largest horizontal distance of an HN point from its first valid sample.
double horizontal_travel(const std::vector<hn::HnFrame>& hn, hn::HnElement e) {
    std::optional<Eigen::Vector2d> first;
    double travel = 0.0;
    for (const hn::HnFrame& f : hn) {
        if (!f.is_valid(e) || !f[e].allFinite()) continue;
        const Eigen::Vector2d p = f[e].head<2>();
        if (!first) first = p;
        travel = std::max(travel, (p - *first).norm());
    }
    return travel;
}

// Central-difference speed of an HN point at frame i, or a negative value when a neighbour is missing.
double speed(const std::vector<hn::HnFrame>& hn, std::size_t i, hn::HnElement e, double rate_hz) {
    if (i == 0 || i + 1 >= hn.size()) return -1.0;
    const hn::HnFrame& a = hn[i - 1];
    const hn::HnFrame& b = hn[i + 1];
    if (!a.is_valid(e) || !b.is_valid(e) || !a[e].allFinite() || !b[e].allFinite()) return -1.0;
    return (b[e] - a[e]).norm() * rate_hz / 2.0;
}

double quantile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    const std::size_t k = std::min(v.size() - 1, std::size_t(p * double(v.size() - 1) + 0.5));
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
    return v[k];
}

std::string format(const char* pattern, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
    char text[400];
    std::snprintf(text, sizeof text, pattern, a, b, c, d);
    return text;
}

}  // namespace

FeetFixedCheck check_feet_fixed(const std::vector<hn::HnFrame>& hn, double scale, double rate_hz,
                                int frames_at_velocity_limit, const FeetFixedOptions& options) {
    FeetFixedCheck c;
    c.left_foot_travel_m = horizontal_travel(hn, hn::HnElement::left_foot);
    c.right_foot_travel_m = horizontal_travel(hn, hn::HnElement::right_foot);

    std::vector<double> hand_speed;  // the faster hand, performer's scale
    hand_speed.reserve(hn.size());
    const double to_performer = scale > 0 ? 1.0 / scale : 1.0;
    for (std::size_t i = 0; i < hn.size(); ++i) {
        const double fastest = std::max(speed(hn, i, hn::HnElement::left_hand, rate_hz), speed(hn, i, hn::HnElement::right_hand, rate_hz));
        if (fastest >= 0) hand_speed.push_back(fastest * to_performer);
    }
    if (!hand_speed.empty()) {
        c.hand_speed_median_mps = quantile(hand_speed, 0.5);
        c.hand_speed_p95_mps = quantile(hand_speed, 0.95);
        c.hand_speed_peak_mps = *std::max_element(hand_speed.begin(), hand_speed.end());
        const auto fast = std::count_if(hand_speed.begin(), hand_speed.end(),
                                        [&](double v) { return v > options.hand_speed_limit_mps; });
        c.fast_hand_fraction = double(fast) / double(hand_speed.size());
    }
    if (!hn.empty()) c.velocity_limit_fraction = double(frames_at_velocity_limit) / double(hn.size());

    const double travel = std::max(c.left_foot_travel_m, c.right_foot_travel_m);
    c.feet_travel = travel > options.max_foot_travel_m;
    c.hands_fast = c.fast_hand_fraction > options.max_fast_hand_fraction;
    c.joints_at_velocity_limit = c.velocity_limit_fraction > options.max_velocity_limit_fraction;
    if (c.feet_travel)
        c.reasons.push_back(format("the performer's feet travel up to %.2f m (robot scale) from where they start: "
                                   "the performer walks or steps, and feet-fixed retargeting holds the robot's "
                                   "feet where they start (stepping needs the preview-control stage)",
                                   travel));
    if (c.hands_fast)
        c.reasons.push_back(format("the performer's hands move faster than %.1f m/s on %.0f%% of the frames (median "
                                   "%.2f, peak %.2f m/s): the thesis found feet-fixed kinematics unstable above "
                                   "1 m/s (section 4.5.5: it ignores the inertial forces)",
                                   options.hand_speed_limit_mps, 100.0 * c.fast_hand_fraction,
                                   c.hand_speed_median_mps, c.hand_speed_peak_mps));
    if (c.joints_at_velocity_limit)
        c.reasons.push_back(format("a joint runs at its velocity limit on %.0f%% of the frames: the robot lags the "
                                   "targets there",
                                   100.0 * c.velocity_limit_fraction));
    return c;
}

}  // namespace mimic::eval
