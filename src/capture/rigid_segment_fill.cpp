#include "rigid_segment_fill.hpp"

#include <algorithm>
#include <optional>

#include "gap_runs.hpp"
#include "rigid_fit.hpp"

namespace mimic::capture {

namespace {

bool measured(const MarkerTake& take, std::size_t f, std::size_t m) {
    return take.visible(f, m) && !take.filled(f, m);
}

// Mates of `marker` measured at frame f, from the group (containing marker) with the most of them.
std::vector<std::size_t> best_mates(const MarkerTake& take, std::size_t f, std::size_t marker,
                                    const ResolvedSegmentGroups& groups) {
    std::vector<std::size_t> best, mates;
    for (const auto& group : groups.groups) {
        if (std::find(group.begin(), group.end(), marker) == group.end()) continue;
        mates.clear();
        for (std::size_t m : group)
            if (m != marker && measured(take, f, m)) mates.push_back(m);
        if (mates.size() > best.size()) best = mates;
    }
    return best;
}

Eigen::Matrix3Xd gather(const MarkerTake& take, std::size_t f, const std::vector<std::size_t>& markers) {
    Eigen::Matrix3Xd p(3, Eigen::Index(markers.size()));
    for (std::size_t i = 0; i < markers.size(); ++i) p.col(Eigen::Index(i)) = take.at(f, markers[i]);
    return p;
}

// Reference frames on one side of a gap: up to `count` frames nearest the gap where the marker
// and all its mates are measured. step = -1 searches backwards from `start`, +1 forwards.
std::vector<std::size_t> reference_frames(const MarkerTake& take, std::size_t marker,
                                          const std::vector<std::size_t>& mates, long start, long step,
                                          std::size_t count) {
    std::vector<std::size_t> refs;
    for (long f = start; f >= 0 && f < long(take.frame_count()) && refs.size() < count; f += step) {
        const auto uf = std::size_t(f);
        if (!measured(take, uf, marker)) continue;
        if (std::all_of(mates.begin(), mates.end(), [&](std::size_t m) { return measured(take, uf, m); }))
            refs.push_back(uf);
    }
    return refs;
}

// Mean placement of the marker at the current mates' pose, from each reference frame's geometry.
std::optional<Eigen::Vector3d> place_from(const MarkerTake& take, std::size_t marker,
                                          const std::vector<std::size_t>& mates,
                                          const std::vector<std::size_t>& refs, const Eigen::Matrix3Xd& now,
                                          double max_fit_rms) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t used = 0;
    for (std::size_t r : refs) {
        const RigidFit fit = fit_rigid(gather(take, r, mates), now);
        if (fit.rms_m > max_fit_rms) continue;
        sum += fit.transform * Eigen::Vector3d(take.at(r, marker));
        ++used;
    }
    if (used == 0) return std::nullopt;
    return sum / double(used);
}

}  // namespace

ResolvedSegmentGroups resolve_segment_groups(const MarkerTake& take, const SegmentGroups& groups) {
    ResolvedSegmentGroups out;
    for (const auto& names : groups) {
        std::vector<std::size_t> group;
        for (const auto& name : names) {
            const int i = take.find(name);
            if (i < 0) {
                if (std::find(out.unknown_markers.begin(), out.unknown_markers.end(), name) ==
                    out.unknown_markers.end())
                    out.unknown_markers.push_back(name);
                continue;
            }
            group.push_back(std::size_t(i));
        }
        if (group.size() >= 2) out.groups.push_back(std::move(group));
    }
    return out;
}

std::size_t rigid_segment_fill_marker(MarkerTake& take, std::size_t marker, const ResolvedSegmentGroups& groups,
                                      const RigidSegmentFillOptions& options) {
    const std::size_t min_mates = std::max<std::size_t>(options.min_mates, 3);
    std::size_t filled = 0;
    const double min_gap_frames = options.min_gap_s * take.rate_hz();
    for (const auto& g : find_gaps(take, marker)) {
        if (double(g.count) < min_gap_frames) continue;
        // The mate set can change inside a gap; references are searched again only when it does.
        std::vector<std::size_t> mates, refs_before, refs_after;
        for (std::size_t f = g.first; f < g.end(); ++f) {
            const auto now_mates = best_mates(take, f, marker, groups);
            if (now_mates.size() < min_mates) continue;
            if (now_mates != mates) {
                mates = now_mates;
                refs_before = reference_frames(take, marker, mates, long(g.first) - 1, -1, options.reference_frames);
                refs_after = reference_frames(take, marker, mates, long(g.end()), +1, options.reference_frames);
            }
            const Eigen::Matrix3Xd now = gather(take, f, mates);
            const auto before = place_from(take, marker, mates, refs_before, now, options.max_fit_rms_m);
            const auto after = place_from(take, marker, mates, refs_after, now, options.max_fit_rms_m);
            if (!before && !after) continue;
            Eigen::Vector3d p;
            if (before && after) {
                const double w = double(f - g.first + 1) / double(g.count + 1);
                p = (1.0 - w) * *before + w * *after;
            } else {
                p = before ? *before : *after;
            }
            take.at(f, marker) = p;
            take.mark_filled(f, marker);
            ++filled;
        }
    }
    return filled;
}

RigidSegmentFillReport rigid_segment_fill(MarkerTake& take, const SegmentGroups& groups,
                                          const RigidSegmentFillOptions& options) {
    const ResolvedSegmentGroups resolved = resolve_segment_groups(take, groups);
    RigidSegmentFillReport report;
    report.unknown_markers = resolved.unknown_markers;
    for (std::size_t m = 0; m < take.marker_count(); ++m)
        report.filled += rigid_segment_fill_marker(take, m, resolved, options);
    return report;
}

}  // namespace mimic::capture
