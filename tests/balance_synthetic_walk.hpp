// Synthetic feet with known stance timings for the balance tests: each foot stands still (its
// centroid 5 cm above the floor, as the HN foot's markers sit), and swings at a constant
// horizontal speed with a brisk rise, so that its lift and landing frames are known exactly.
#pragma once

#include <cmath>
#include <cstddef>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "src/balance/stance_phases.hpp"

namespace mimic::test {

struct SyntheticSwing {
    int foot = 0;                 // 0 left, 1 right
    std::size_t lift = 0, land = 0;  // frames: last contact frame is lift - 1, first new contact land
    Eigen::Vector2d to = Eigen::Vector2d::Zero();  // landing position (x, y)
    double yaw_to = 0.0;
    double height = 0.15;         // rise of the centroid at mid-swing
};

struct SyntheticFeet {
    double rate = 120.0;
    balance::FootSamples left, right;
};

// Frames 0..n-1; the feet start at (0, +-0.095) facing +x. noise_m: Gaussian per coordinate.
inline SyntheticFeet synthetic_feet(std::size_t n, double rate, const std::vector<SyntheticSwing>& swings,
                                    double noise_m = 0.0, unsigned seed = 7) {
    SyntheticFeet out;
    out.rate = rate;
    balance::FootSamples* feet[2] = {&out.left, &out.right};
    for (int s = 0; s < 2; ++s) {
        Eigen::Vector2d at(0.0, s == 0 ? 0.095 : -0.095);
        double yaw = 0.0;
        feet[s]->position.assign(n, Eigen::Vector3d(at.x(), at.y(), 0.05));
        feet[s]->forward.assign(n, Eigen::Vector2d::UnitX());
        std::size_t done = 0;
        for (const SyntheticSwing& w : swings) {
            if (w.foot != s) continue;
            for (std::size_t i = done; i < std::min(n, w.lift); ++i) {
                feet[s]->position[i] = Eigen::Vector3d(at.x(), at.y(), 0.05);
                feet[s]->forward[i] = Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
            }
            for (std::size_t i = w.lift; i < std::min(n, w.land); ++i) {
                // tau from 0 at lift - 1 (last stance frame) to 1 at land.
                const double tau = double(i - w.lift + 1) / double(w.land - w.lift + 1);
                const Eigen::Vector2d p = at + (w.to - at) * tau;
                const double a = yaw + (w.yaw_to - yaw) * tau;
                // A brisk rise and fall (sin^0.3: 44% of the height one frame in at 120 Hz), as a
                // heel leaves the floor and lands, so the lift and landing frames are sharp.
                const double rise = std::pow(std::sin(std::numbers::pi * tau), 0.3);
                feet[s]->position[i] = Eigen::Vector3d(p.x(), p.y(), 0.05 + w.height * rise);
                feet[s]->forward[i] = Eigen::Vector2d(std::cos(a), std::sin(a));
            }
            at = w.to, yaw = w.yaw_to, done = w.land;
        }
        for (std::size_t i = done; i < n; ++i) {
            feet[s]->position[i] = Eigen::Vector3d(at.x(), at.y(), 0.05);
            feet[s]->forward[i] = Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
        }
    }
    if (noise_m > 0) {
        std::mt19937 rng(seed);
        std::normal_distribution<double> g(0.0, noise_m);
        for (balance::FootSamples* f : feet)
            for (Eigen::Vector3d& p : f->position) p += Eigen::Vector3d(g(rng), g(rng), g(rng));
    }
    return out;
}

// A straight walk at `rate`: 1 s standing, then `steps` steps alternating left, right, ... each
// swing 0.4 s with 0.15 s of double support between, stride `stride` (the first and last steps
// half a stride), then 1 s standing. Returns the swings; n receives the frame count.
inline std::vector<SyntheticSwing> straight_walk(double rate, int steps, double stride, std::size_t& n) {
    std::vector<SyntheticSwing> out;
    const auto frames = [rate](double s) { return std::size_t(std::lround(s * rate)); };
    std::size_t t = frames(1.0);
    double x[2] = {0.0, 0.0};
    for (int k = 0; k < steps; ++k) {
        const int foot = k % 2;
        const double dx = (k == 0 || k == steps - 1) ? 0.5 * stride : stride;
        x[foot] += dx;
        SyntheticSwing w;
        w.foot = foot, w.lift = t, w.land = t + frames(0.4);
        w.to = Eigen::Vector2d(x[foot], foot == 0 ? 0.095 : -0.095);
        out.push_back(w);
        t = w.land + frames(0.15);
    }
    n = t + frames(1.0);
    return out;
}

}  // namespace mimic::test
