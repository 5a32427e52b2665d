#include "segment_mates.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "gap_runs.hpp"

namespace mimic::capture {

std::vector<RankedMate> rank_mates_by_rigidity(const MarkerTake& take, std::size_t marker,
                                               const std::vector<std::size_t>& candidates, std::size_t begin,
                                               std::size_t end, std::size_t min_common_frames,
                                               double max_distance_sd_m) {
    auto measured = [&](std::size_t f, std::size_t m) { return capture::measured(take, f, m); };
    end = std::min(end, take.frame_count());
    std::vector<RankedMate> out;
    for (std::size_t c : candidates) {
        if (c == marker) continue;
        // Welford's running mean and variance: one pass, no cancellation.
        double mean = 0.0, m2 = 0.0;
        std::size_t n = 0;
        for (std::size_t f = begin; f < end; ++f) {
            if (!measured(f, marker) || !measured(f, c)) continue;
            const double d = (take.at(f, c) - take.at(f, marker)).norm();
            ++n;
            const double delta = d - mean;
            mean += delta / double(n);
            m2 += delta * (d - mean);
        }
        if (n < std::max<std::size_t>(min_common_frames, 2)) continue;
        const double sd = std::sqrt(m2 / double(n - 1));
        if (sd <= max_distance_sd_m) out.push_back({c, sd});
    }
    std::stable_sort(out.begin(), out.end(),
                     [](const RankedMate& a, const RankedMate& b) { return a.distance_sd_m < b.distance_sd_m; });
    return out;
}

}  // namespace mimic::capture

#include <limits>

#include "rigid_fit.hpp"

namespace mimic::capture {

namespace {

// Frames used per side when rehearsing a mate set (spread over the horizon): enough to average
// the skin motion, few enough to score tens of sets per gap.
constexpr std::size_t kRehearsalSamples = 12;

Eigen::Matrix3Xd gather_points(const MarkerTake& take, std::size_t f, const std::vector<std::size_t>& markers) {
    Eigen::Matrix3Xd p(3, Eigen::Index(markers.size()));
    for (std::size_t i = 0; i < markers.size(); ++i) p.col(Eigen::Index(i)) = take.at(f, markers[i]);
    return p;
}

// Sum of squared errors and count of the rehearsal of `set` on one side (step -1: before the gap).
void rehearse(const MarkerTake& take, std::size_t marker, const std::vector<std::size_t>& set, long edge, long step,
              std::size_t horizon, double& sum, std::size_t& count) {
    auto measured = [&](long f, std::size_t m) {
        return f >= 0 && f < long(take.frame_count()) && take.visible(std::size_t(f), m) &&
               !take.filled(std::size_t(f), m);
    };
    auto all_measured = [&](long f) {
        if (!measured(f, marker)) return false;
        for (std::size_t m : set)
            if (!measured(f, m)) return false;
        return true;
    };
    if (!all_measured(edge)) return;
    const Eigen::Matrix3Xd from = gather_points(take, std::size_t(edge), set);
    const Eigen::Vector3d p_edge = take.at(std::size_t(edge), marker);
    const std::size_t stride = std::max<std::size_t>(1, horizon / kRehearsalSamples);
    for (std::size_t k = stride; k <= horizon; k += stride) {
        const long f = edge + step * long(k);
        if (!all_measured(f)) continue;
        const RigidFit fit = fit_rigid(from, gather_points(take, std::size_t(f), set));
        sum += (fit.transform * p_edge - Eigen::Vector3d(take.at(std::size_t(f), marker))).squaredNorm();
        ++count;
    }
}

}  // namespace

std::vector<MateSetChoice> rank_mate_sets_by_prediction(const MarkerTake& take, std::size_t marker,
                                                        const std::vector<std::size_t>& pool, std::size_t gap_first,
                                                        std::size_t gap_end, std::size_t horizon, std::size_t min_mates,
                                                        std::size_t max_mates, std::size_t max_pool) {
    std::vector<MateSetChoice> out;
    const std::size_t n = std::min(pool.size(), max_pool);
    if (n < min_mates || horizon == 0) return out;
    std::vector<std::size_t> set;
    // Every subset of the first n pool entries by bit mask (n <= 7 by default: under 128 masks).
    for (std::uint32_t mask = 1; mask < (1u << n); ++mask) {
        const auto size = std::size_t(std::popcount(mask));
        if (size < min_mates || size > max_mates) continue;
        set.clear();
        for (std::size_t i = 0; i < n; ++i)
            if (mask & (1u << i)) set.push_back(pool[i]);
        double sum = 0.0;
        std::size_t count = 0;
        rehearse(take, marker, set, long(gap_first) - 1, -1, horizon, sum, count);
        rehearse(take, marker, set, long(gap_end), +1, horizon, sum, count);
        if (count == 0) continue;
        out.push_back({set, std::sqrt(sum / double(count))});
    }
    // Stable: equal scores keep the mask order, so the choice is deterministic.
    std::stable_sort(out.begin(), out.end(), [](const MateSetChoice& a, const MateSetChoice& b) {
        return a.prediction_rms_m < b.prediction_rms_m;
    });
    return out;
}

MateSetChoice choose_mates_by_prediction(const MarkerTake& take, std::size_t marker,
                                         const std::vector<std::size_t>& pool, std::size_t gap_first,
                                         std::size_t gap_end, std::size_t horizon, std::size_t min_mates,
                                         std::size_t max_mates, std::size_t max_pool) {
    auto sets = rank_mate_sets_by_prediction(take, marker, pool, gap_first, gap_end, horizon, min_mates, max_mates,
                                             max_pool);
    return sets.empty() ? MateSetChoice{} : std::move(sets.front());
}

}  // namespace mimic::capture
