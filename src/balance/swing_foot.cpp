#include "src/balance/swing_foot.hpp"

#include <algorithm>
#include <cmath>

namespace mimic::balance {

double minimum_jerk(double tau) {
    const double t = std::clamp(tau, 0.0, 1.0);
    return t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
}

double minimum_jerk_rate(double tau) {
    const double t = std::clamp(tau, 0.0, 1.0);
    return 30.0 * t * t * (1.0 - t) * (1.0 - t);  // d/dτ (10τ³ − 15τ⁴ + 6τ⁵)
}

void plan_swing(const Footprint& lift, const Footprint& land, const Eigen::Vector2d* human_xy,
                const double* human_height, const SwingOptions& options, FootPose* out) {
    const std::size_t lift_frame = lift.end_frame - 1, land_frame = land.begin_frame;
    if (land_frame <= lift_frame + 1) return;
    const std::size_t n = land_frame - lift_frame;
    double h = options.max_height_m;
    if (human_height) {
        double peak = 0.0;
        for (std::size_t j = 0; j <= n; ++j) peak = std::max(peak, human_height[j]);
        h = std::clamp(peak, options.min_height_m, std::max(options.min_height_m, options.max_height_m));
    }
    const Eigen::Vector2d a = lift.robot.head<2>(), b = land.robot.head<2>();
    const Eigen::Vector2d da = a - human_xy[0], db = b - human_xy[n];
    const double dyaw = wrap_angle(land.robot.z() - lift.robot.z());
    for (std::size_t j = 1; j < n; ++j) {
        const double tau = double(j) / double(n);
        const double sigma = minimum_jerk(tau);
        // The human path at the share sigma of the swing's duration, linear between frames.
        const double u = sigma * double(n);
        const std::size_t k = std::min(n - 1, std::size_t(u));
        const double w = u - double(k);
        const Eigen::Vector2d hp = (1.0 - w) * human_xy[k] + w * human_xy[k + 1];
        const Eigen::Vector2d p = hp + (1.0 - sigma) * da + sigma * db;
        FootPose& o = out[j - 1];
        o.x = p.x(), o.y = p.y();
        o.z = h * (tau < 0.5 ? minimum_jerk(2.0 * tau) : minimum_jerk(2.0 - 2.0 * tau));
        o.yaw = lift.robot.z() + dyaw * sigma;
    }
}

std::vector<FootPose> foot_trajectory(const std::vector<Footprint>& footprints, Foot foot,
                                      const std::vector<Eigen::Vector3d>& human, double floor_z,
                                      const SwingOptions& options, const FootPose& fallback) {
    const std::size_t n = human.size();
    std::vector<FootPose> out(n, fallback);
    std::vector<const Footprint*> mine;
    for (const Footprint& f : footprints)
        if (f.foot == foot) mine.push_back(&f);
    if (mine.empty()) return out;
    const auto stand = [](const Footprint& f) { return FootPose{f.robot.x(), f.robot.y(), 0.0, f.robot.z()}; };
    std::vector<Eigen::Vector2d> xy(n);
    std::vector<double> height(n);
    for (std::size_t i = 0; i < n; ++i) xy[i] = human[i].head<2>(), height[i] = human[i].z() - floor_z;
    for (std::size_t i = 0; i < std::min(n, mine.front()->begin_frame); ++i) out[i] = stand(*mine.front());
    for (std::size_t k = 0; k < mine.size(); ++k) {
        const Footprint& f = *mine[k];
        for (std::size_t i = f.begin_frame; i < std::min(n, f.end_frame); ++i) out[i] = stand(f);
        if (k + 1 < mine.size()) {
            const Footprint& g = *mine[k + 1];
            if (g.begin_frame <= n && f.end_frame >= 1)
                plan_swing(f, g, &xy[f.end_frame - 1], &height[f.end_frame - 1], options, &out[f.end_frame]);
        } else {
            for (std::size_t i = f.end_frame; i < n; ++i) out[i] = stand(f);
        }
    }
    return out;
}

}  // namespace mimic::balance
