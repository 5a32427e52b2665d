#include "segment_rigidity.hpp"

#include <algorithm>
#include <cmath>

#include "gap_runs.hpp"
#include "rigid_fit.hpp"

namespace mimic::capture {

std::vector<SegmentRigidity> segment_rigidity(const MarkerTake& take, const ResolvedSegmentGroups& groups,
                                              std::size_t min_markers) {
    // Five Procrustes rounds: the results move by under a micrometre after the second (2 against
    // 10 rounds: at most 0.26 um on CMU 02_05, 0.06 um on the Plug-in Gait trial).
    constexpr int kProcrustesRounds = 5;
    std::vector<SegmentRigidity> out;
    for (std::size_t g = 0; g < groups.groups.size(); ++g) {
        const auto& ids = groups.groups[g];
        const std::size_t n = ids.size();
        if (n < std::max<std::size_t>(min_markers, 3)) continue;
        std::vector<std::size_t> frames;
        for (std::size_t f = 0; f < take.frame_count(); ++f) {
            bool all = true;
            for (std::size_t m : ids) all = all && measured(take, f, m);
            if (all) frames.push_back(f);
        }
        if (frames.size() < 2) continue;
        std::vector<Eigen::Matrix3Xd> shapes(frames.size(), Eigen::Matrix3Xd(3, n));
        for (std::size_t k = 0; k < frames.size(); ++k)
            for (std::size_t j = 0; j < n; ++j) shapes[k].col(j) = take.at(frames[k], ids[j]);
        Eigen::Matrix3Xd mean = shapes.front();
        std::vector<Eigen::Matrix3Xd> deviation(frames.size());
        for (int round = 0; round < kProcrustesRounds; ++round) {
            Eigen::Matrix3Xd sum = Eigen::Matrix3Xd::Zero(3, n);
            for (std::size_t k = 0; k < frames.size(); ++k) {
                const Eigen::Matrix3Xd local = fit_rigid(shapes[k], mean).transform * shapes[k];
                sum += local;
                deviation[k] = local;
            }
            mean = sum / double(frames.size());
            for (auto& d : deviation) d -= mean;
        }
        SegmentRigidity segment{g, frames.size(), {}};
        Eigen::Matrix3Xd others_mean(3, n - 1), others(3, n - 1);
        for (std::size_t j = 0; j < n; ++j) {
            for (std::size_t c = 0, q = 0; c < n; ++c)
                if (c != j) others_mean.col(q++) = mean.col(c);
            double sum_sq = 0.0, step_sq = 0.0, placed_sq = 0.0;
            std::size_t steps = 0;
            for (std::size_t k = 0; k < frames.size(); ++k) {
                sum_sq += deviation[k].col(j).squaredNorm();
                if (k > 0 && frames[k] == frames[k - 1] + 1) {
                    step_sq += (deviation[k].col(j) - deviation[k - 1].col(j)).squaredNorm();
                    ++steps;
                }
                if (n < 4) continue;  // two others cannot place it
                for (std::size_t c = 0, q = 0; c < n; ++c)
                    if (c != j) others.col(q++) = shapes[k].col(c);
                const Eigen::Vector3d placed = fit_rigid(others_mean, others).transform * Eigen::Vector3d(mean.col(j));
                placed_sq += (placed - shapes[k].col(j)).squaredNorm();
            }
            const double count = double(frames.size());
            segment.markers.push_back({ids[j], std::sqrt(sum_sq / count),
                                       steps ? std::sqrt(step_sq / double(steps) / 2.0) : 0.0,
                                       n < 4 ? 0.0 : std::sqrt(placed_sq / count)});
        }
        out.push_back(std::move(segment));
    }
    return out;
}

}  // namespace mimic::capture
