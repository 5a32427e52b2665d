#include "gap_fill_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "gap_runs.hpp"
#include "rigid_fit.hpp"

namespace mimic::capture {

namespace {
// Draws per trial before a marker with no measured stretch of the gap's length is given up.
constexpr int kMaxDraws = 1000;
}  // namespace

std::vector<std::size_t> fully_visible_markers(const MarkerTake& take) {
    std::vector<std::size_t> out;
    for (std::size_t m = 0; m < take.marker_count(); ++m) {
        bool all = take.frame_count() > 0;
        for (std::size_t f = 0; f < take.frame_count() && all; ++f) all = take.visible(f, m);
        if (all) out.push_back(m);
    }
    return out;
}

std::vector<GapTrial> plan_gap_trials(const MarkerTake& take, const std::vector<std::size_t>& markers,
                                      std::size_t gap_frames, std::size_t per_marker, std::size_t margin,
                                      std::uint64_t seed) {
    std::vector<GapTrial> trials;
    if (gap_frames == 0 || take.frame_count() < gap_frames + 2 * margin) return trials;
    const std::uint64_t positions = take.frame_count() - gap_frames - 2 * margin + 1;
    std::mt19937_64 rng(seed);
    auto measured_throughout = [&](std::size_t m, std::size_t first) {
        for (std::size_t f = first; f < first + gap_frames; ++f)
            if (!measured(take, f, m)) return false;
        return true;
    };
    for (std::size_t m : markers)
        for (std::size_t k = 0; k < per_marker; ++k)
            for (int draw = 0; draw < kMaxDraws; ++draw) {
                const std::size_t first = margin + std::size_t(rng() % positions);
                if (!measured_throughout(m, first)) continue;
                trials.push_back({m, first, gap_frames});
                break;
            }
    return trials;
}

bool mates_visible_throughout(const MarkerTake& take, const GapTrial& trial, const ResolvedSegmentGroups& groups,
                              std::size_t min_mates) {
    for (std::size_t f = trial.first; f < trial.first + trial.count; ++f) {
        std::size_t best = 0;
        for (const auto& group : groups.groups) {
            if (std::find(group.begin(), group.end(), trial.marker) == group.end()) continue;
            std::size_t seen = 0;
            for (std::size_t m : group) seen += (m != trial.marker && take.visible(f, m)) ? 1 : 0;
            best = std::max(best, seen);
        }
        if (best < min_mates) return false;
    }
    return true;
}

std::vector<SegmentRigidity> segment_rigidity(const MarkerTake& take, const ResolvedSegmentGroups& groups,
                                              std::size_t min_markers) {
    // Five Procrustes rounds: the mean shape moves by well under a micrometre after the second.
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
                for (std::size_t c = 0, q = 0; c < n; ++c)
                    if (c != j) others.col(q++) = shapes[k].col(c);
                const Eigen::Vector3d placed = fit_rigid(others_mean, others).transform * Eigen::Vector3d(mean.col(j));
                placed_sq += (placed - shapes[k].col(j)).squaredNorm();
            }
            const double count = double(frames.size());
            segment.markers.push_back({ids[j], std::sqrt(sum_sq / count),
                                       steps ? std::sqrt(step_sq / double(steps) / 2.0) : 0.0,
                                       std::sqrt(placed_sq / count)});
        }
        out.push_back(std::move(segment));
    }
    return out;
}

GapFillScore score_gap_fill(const MarkerTake& truth, const std::vector<GapTrial>& trials, const MarkerFiller& fill) {
    GapFillScore score;
    MarkerTake work = truth;
    double sum_sq = 0.0;
    for (const GapTrial& t : trials) {
        for (std::size_t f = t.first; f < t.first + t.count; ++f) work.set_missing(f, t.marker);
        fill(work, t.marker);
        for (std::size_t f = t.first; f < t.first + t.count; ++f) {
            if (!work.visible(f, t.marker)) {
                ++score.unfilled;
                continue;
            }
            const double e = (work.at(f, t.marker) - truth.at(f, t.marker)).norm();
            sum_sq += e * e;
            score.max_m = std::max(score.max_m, e);
            ++score.samples;
        }
        // Restore the marker (the filler may have written anywhere in its track).
        for (std::size_t f = 0; f < truth.frame_count(); ++f) {
            work.at(f, t.marker) = truth.at(f, t.marker);
            work.mark_filled(f, t.marker, truth.filled(f, t.marker));
        }
        ++score.trials;
    }
    score.rms_m = score.samples ? std::sqrt(sum_sq / double(score.samples)) : 0.0;
    return score;
}

}  // namespace mimic::capture
