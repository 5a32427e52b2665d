#include "gap_fill_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "gap_runs.hpp"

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
