#include "rigid_segment_fill.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

#include "butterworth.hpp"
#include "centroid_frame_bridge.hpp"
#include "gap_runs.hpp"
#include "interpolation_gap_fill.hpp"
#include "rigid_fit.hpp"
#include "segment_mates.hpp"

namespace mimic::capture {

namespace {

// The samples a marker's fill adds, (frame, lab position): collected while the take is only read,
// written afterwards, so that markers can be filled side by side (rigid_segment_fill's threads).
using FillSamples = std::vector<std::pair<std::size_t, Eigen::Vector3d>>;

Eigen::Matrix3Xd gather(const MarkerTake& take, std::size_t f, const std::vector<std::size_t>& markers) {
    Eigen::Matrix3Xd p(3, Eigen::Index(markers.size()));
    for (std::size_t i = 0; i < markers.size(); ++i) p.col(Eigen::Index(i)) = take.at(f, markers[i]);
    return p;
}

// Every marker sharing a segment group with `marker`.
std::vector<std::size_t> candidate_mates(std::size_t marker, const ResolvedSegmentGroups& groups) {
    std::vector<std::size_t> out;
    for (const auto& group : groups.groups) {
        if (std::find(group.begin(), group.end(), marker) == group.end()) continue;
        for (std::size_t m : group)
            if (m != marker && std::find(out.begin(), out.end(), m) == out.end()) out.push_back(m);
    }
    return out;
}

// The best `max_mates` ranked mates measured at frame f.
std::vector<std::size_t> mates_at(const MarkerTake& take, std::size_t f, const std::vector<RankedMate>& ranked,
                                  std::size_t max_mates) {
    std::vector<std::size_t> out;
    for (const RankedMate& r : ranked) {
        if (out.size() == max_mates) break;
        if (measured(take, f, r.marker)) out.push_back(r.marker);
    }
    return out;
}

// Bridges the gaps of the one-marker local track. The smoothed spline runs through the low-passed
// samples (so frame-to-frame jitter of the mates' fit does not set the end slopes) and adds the
// residual of the two edge samples, interpolated linearly, so the bridge still meets both ends.
void bridge_local_track(MarkerTake& local, const RigidSegmentFillOptions& options) {
    InterpolationGapFillOptions bridge;
    bridge.max_gap_s = std::numeric_limits<double>::infinity();
    if (options.local_fill == LocalFill::linear) {
        linear_fill_marker(local, 0, bridge);
        return;
    }
    if (options.local_fill == LocalFill::spline) {
        cubic_spline_fill_marker(local, 0, bridge);
        return;
    }
    MarkerTake smooth = local;
    ButterworthOptions lp;
    lp.cutoff_hz = std::min(options.local_cutoff_hz, 0.45 * local.rate_hz());
    zero_phase_lowpass(smooth, lp);
    cubic_spline_fill_marker(smooth, 0, bridge);
    for (const auto& g : find_gaps(local, 0)) {
        if (!g.interior()) continue;
        const Eigen::Vector3d r0 = local.at(g.first - 1, 0) - smooth.at(g.first - 1, 0);
        const Eigen::Vector3d r1 = local.at(g.end(), 0) - smooth.at(g.end(), 0);
        for (std::size_t f = g.first; f < g.end(); ++f) {
            if (!smooth.visible(f, 0)) continue;
            const double w = double(f - g.first + 1) / double(g.count + 1);
            local.at(f, 0) = Eigen::Vector3d(smooth.at(f, 0)) + (1.0 - w) * r0 + w * r1;
            local.mark_filled(f, 0);
        }
    }
}

// The mates' measured samples over the window [w0, w1) (NaN elsewhere), low-passed at
// pose_cutoff_hz (each measured run on its own; 0: as measured).
MarkerTake mate_tracks(const MarkerTake& take, const std::vector<std::size_t>& mates, std::size_t w0,
                       std::size_t w1, const RigidSegmentFillOptions& options) {
    MarkerTake tracks(std::vector<std::string>(mates.size()), take.rate_hz(), w1 - w0);
    for (std::size_t f = w0; f < w1; ++f)
        for (std::size_t k = 0; k < mates.size(); ++k)
            if (measured(take, f, mates[k])) tracks.at(f - w0, k) = take.at(f, mates[k]);
    if (options.pose_cutoff_hz > 0.0 && take.rate_hz() > 0.0) {
        ButterworthOptions lp;
        lp.cutoff_hz = std::min(options.pose_cutoff_hz, 0.45 * take.rate_hz());
        zero_phase_lowpass(tracks, lp);
    }
    return tracks;
}

// Each mate's weight in the pose fit: 1 / (s^2 + mate_weight_floor_m^2), s the spread of its
// distance to `marker` over the window [w0, w1) where both are measured (all 1 with no floor).
Eigen::VectorXd mate_weights(const MarkerTake& take, std::size_t marker, const std::vector<std::size_t>& mates,
                             std::size_t w0, std::size_t w1, const RigidSegmentFillOptions& options) {
    Eigen::VectorXd w = Eigen::VectorXd::Ones(Eigen::Index(mates.size()));
    const double floor = options.mate_weight_floor_m;
    if (!(floor > 0.0)) return w;
    for (std::size_t k = 0; k < mates.size(); ++k) {
        double mean = 0.0, m2 = 0.0;
        std::size_t count = 0;
        for (std::size_t f = w0; f < w1; ++f) {
            if (!measured(take, f, mates[k]) || !measured(take, f, marker)) continue;
            const double d = (take.at(f, mates[k]) - take.at(f, marker)).norm();
            const double delta = d - mean;
            mean += delta / double(++count);
            m2 += delta * (d - mean);
        }
        const double variance = count > 1 ? m2 / double(count - 1) : 0.0;
        w[Eigen::Index(k)] = 1.0 / (variance + floor * floor);
    }
    return w;
}

// The mates' pose (reference -> frame, the reference being their positions at `first`) at every
// frame of the window [w0, w1) where all are measured and fit rigidly within max_fit_rms_m;
// `ok[i]` says which. The pose is fitted to the mates' low-passed tracks (mate_tracks), each mate
// weighted by mate_weights. `each(i, f, to_local)` is called on those frames, to_local the pose's
// inverse.
template <class EachFrame>
void mate_poses(const MarkerTake& take, std::size_t marker, const std::vector<std::size_t>& mates, std::size_t first,
                std::size_t w0, std::size_t w1, const RigidSegmentFillOptions& options,
                std::vector<Eigen::Isometry3d>& pose, std::vector<unsigned char>& ok, EachFrame each) {
    const MarkerTake tracks = mate_tracks(take, mates, w0, w1, options);
    const Eigen::VectorXd weights = mate_weights(take, marker, mates, w0, w1, options);
    const bool weighted = options.mate_weight_floor_m > 0.0;
    std::vector<std::size_t> all(mates.size());
    for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
    const Eigen::Matrix3Xd reference = gather(tracks, first - w0, all);
    const std::size_t n = w1 - w0;
    pose.assign(n, Eigen::Isometry3d::Identity());
    ok.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t f = w0 + i;
        if (!std::all_of(mates.begin(), mates.end(), [&](std::size_t m) { return measured(take, f, m); })) continue;
        // Whether the mates are rigid here is judged by the plain fit, all mates alike: the weighted
        // one leaves a mate it weighs down far off, and a set whose loose mate alone sets the turn
        // about the others' axis must still be refused.
        // The weighted fit's plain RMS bounds the plain fit's from above (the plain fit minimises
        // it), so the plain fit is needed only where the weighted one misses the bound: the same
        // frames are refused, with one SVD per frame instead of two.
        const Eigen::Matrix3Xd points = gather(tracks, i, all);
        const RigidFit fit = weighted ? fit_rigid(reference, points, weights) : fit_rigid(reference, points);
        const double limit = options.max_fit_rms_m;
        if (!(fit.rms_m <= limit) && !(weighted && fit_rigid(reference, points).rms_m <= limit)) continue;
        pose[i] = fit.transform;
        ok[i] = 1;
        each(i, f, fit.transform.inverse());
    }
}

// Fills frames [first, end) of `marker` (all inside one gap of the marker, every frame with the
// same measured `mates`) from the marker's track in the mates' frame over [w0, w1).
void fill_run(const MarkerTake& take, std::size_t marker, const std::vector<std::size_t>& mates, std::size_t first,
              std::size_t end, std::size_t w0, std::size_t w1, const RigidSegmentFillOptions& options,
              FillSamples& out) {
    const std::size_t n = w1 - w0;
    // The marker in the mates' frame per window frame; unusable frames keep NaN.
    std::vector<Eigen::Isometry3d> pose;
    std::vector<unsigned char> pose_ok;
    MarkerTake local({"local"}, take.rate_hz(), n);
    mate_poses(take, marker, mates, first, w0, w1, options, pose, pose_ok,
               [&](std::size_t i, std::size_t f, const Eigen::Isometry3d& to_local) {
                   if (measured(take, f, marker)) local.at(i, 0) = to_local * Eigen::Vector3d(take.at(f, marker));
               });
    // Bridge the local track; what the bridge cannot reach (one side only) holds the nearest sample.
    bridge_local_track(local, options);
    for (std::size_t f = first; f < end; ++f) {
        const std::size_t i = f - w0;
        if (!pose_ok[i]) continue;
        Eigen::Vector3d c = local.at(i, 0);
        if (!c.allFinite()) {
            std::size_t best = n;
            for (std::size_t j = 0; j < n; ++j)
                if (local.visible(j, 0) && !local.filled(j, 0) &&
                    (best == n || (j > i ? j - i : i - j) < (best > i ? best - i : i - best)))
                    best = j;
            if (best == n) continue;
            c = local.at(best, 0);
        }
        out.emplace_back(f, pose[i] * c);
    }
}

// Markers measured throughout [first, end) other than the marker and its mates, nearest to the
// marker at the gap edges first, each kept only while the frames with every kept one measured
// stay at least 80% of the window's (a neighbour that is often missing would starve the fit).
std::vector<std::size_t> regression_neighbours(const MarkerTake& take, std::size_t marker,
                                               const std::vector<std::size_t>& mates, std::size_t first,
                                               std::size_t end, std::size_t w0, std::size_t w1, std::size_t max) {
    std::vector<std::pair<double, std::size_t>> ranked;
    for (std::size_t m = 0; m < take.marker_count(); ++m) {
        if (m == marker || std::find(mates.begin(), mates.end(), m) != mates.end()) continue;
        bool throughout = true;
        for (std::size_t f = first; f < end && throughout; ++f) throughout = measured(take, f, m);
        if (!throughout) continue;
        double sum = 0.0;
        int count = 0;
        for (std::size_t f : {first > 0 ? first - 1 : first, end}) {
            if (f >= take.frame_count() || !measured(take, f, m) || !measured(take, f, marker)) continue;
            sum += (take.at(f, m) - take.at(f, marker)).norm();
            ++count;
        }
        if (count > 0) ranked.push_back({sum / count, m});
    }
    std::sort(ranked.begin(), ranked.end());
    std::vector<unsigned char> usable(w1 - w0, 0);
    std::size_t base = 0;
    for (std::size_t f = w0; f < w1; ++f) base += usable[f - w0] = measured(take, f, marker);
    std::vector<std::size_t> out;
    for (const auto& [distance, m] : ranked) {
        if (out.size() == max) break;
        std::size_t kept = 0;
        for (std::size_t f = w0; f < w1; ++f) kept += usable[f - w0] && measured(take, f, m);
        if (10 * kept < 8 * base) continue;
        for (std::size_t f = w0; f < w1; ++f) usable[f - w0] = usable[f - w0] && measured(take, f, m);
        out.push_back(m);
    }
    return out;
}

// The marker over frames [first, end) in the lab, its local track (in the mates' frame) bridged by
// regression on its neighbours' local tracks over [w0, w1) (local_track_regression.hpp); NaN
// where not bridged. validation_rms_m: the bridge's error on its pseudo-gaps.
// The regression options narrowed to the setting `chosen` (members_share_setting): the member's
// cross-validation then scores that neighbour count and edge setting alone (with relaxing offsets,
// also the straight blend they extend) and picks only the ridge weight, which depends on how
// collinear the neighbours are in the member's own frame (sharing it too: 2.51 against 2.49 mm at
// 1 s on CMU 02_05, the rest alike); its validation error is the member's weight in the average.
LocalTrackRegressionOptions single_setting(const LocalTrackRegressionOptions& base, const LocalTrackBridge& chosen) {
    LocalTrackRegressionOptions o = base;
    o.neighbour_counts = {chosen.neighbours};
    o.edge_frames = {chosen.edge_frames};
    o.edge_slope_decay_frames = {chosen.edge_slope_decay_frames};
    o.edge_offset_decay_frames.clear();
    if (chosen.edge_offset_decay_frames > 0.0) o.edge_offset_decay_frames = {chosen.edge_offset_decay_frames};
    return o;
}

// setting: what the cross-validation chose (or, given `reuse`, that setting again).
struct LabBridge {
    Eigen::Matrix3Xd lab;
    double validation_rms_m = 0.0;
    LocalTrackBridge setting;
};

// reuse: bridge with this setting instead of cross-validating (members_share_setting).
LabBridge regression_bridge(const MarkerTake& take, std::size_t marker, const std::vector<std::size_t>& mates,
                            std::size_t first, std::size_t end, std::size_t w0, std::size_t w1,
                            const RigidSegmentFillOptions& options, const LocalTrackBridge* reuse = nullptr) {
    const std::size_t n = w1 - w0;
    const auto neighbours = regression_neighbours(take, marker, mates, first, end, w0, w1, options.max_neighbours);
    LocalTracks tracks;
    tracks.target.setConstant(3, Eigen::Index(n), std::numeric_limits<double>::quiet_NaN());
    tracks.neighbours.assign(neighbours.size(), tracks.target);
    std::vector<Eigen::Isometry3d> pose;
    std::vector<unsigned char> pose_ok;
    mate_poses(take, marker, mates, first, w0, w1, options, pose, pose_ok,
               [&](std::size_t i, std::size_t f, const Eigen::Isometry3d& to_local) {
                   const auto c = Eigen::Index(i);
                   if (measured(take, f, marker)) tracks.target.col(c) = to_local * Eigen::Vector3d(take.at(f, marker));
                   for (std::size_t k = 0; k < neighbours.size(); ++k)
                       if (measured(take, f, neighbours[k]))
                           tracks.neighbours[k].col(c) = to_local * Eigen::Vector3d(take.at(f, neighbours[k]));
               });
    LabBridge out;
    const LocalTrackRegressionOptions regression =
        reuse ? single_setting(options.regression, *reuse) : options.regression;
    out.setting = bridge_local_track_by_regression(tracks, first - w0, end - w0, regression);
    const LocalTrackBridge& bridge = out.setting;
    out.validation_rms_m = bridge.validation_rms_m;
    out.lab.setConstant(3, Eigen::Index(end - first), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t f = first; f < end; ++f) {
        const Eigen::Vector3d c = bridge.fill.col(Eigen::Index(f - first));
        if (pose_ok[f - w0] && c.allFinite()) out.lab.col(Eigen::Index(f - first)) = pose[f - w0] * c;
    }
    return out;
}

// The finite columns of `lab` (frames [first, ...)) as filled samples.
void collect_fill(FillSamples& out, std::size_t first, const Eigen::Matrix3Xd& lab) {
    for (Eigen::Index i = 0; i < lab.cols(); ++i)
        if (lab.col(i).allFinite()) out.emplace_back(first + std::size_t(i), lab.col(i));
}

void fill_run_by_regression(const MarkerTake& take, std::size_t marker, const std::vector<std::size_t>& mates,
                            std::size_t first, std::size_t end, std::size_t w0, std::size_t w1,
                            const RigidSegmentFillOptions& options, FillSamples& out) {
    collect_fill(out, first, regression_bridge(take, marker, mates, first, end, w0, w1, options).lab);
}

// The bridges of the `mate_sets` best-rehearsed mate sets, averaged per frame with weights
// 1 / (validation error)^2. Sets carried by different mates slide differently on the skin, so
// their errors are partly independent and the average beats each one, the best-rehearsed included;
// picking the one set with the least validation error instead is worse (the pseudo-gaps are few,
// their errors noisy). Measured in docs/capture-cleaning.md (rigid fill: 3.77 -> 3.52 mm on CMU,
// 2.42 -> 2.20 mm on Plug-in Gait at 1 s with 8 sets).
void fill_by_mate_ensemble(const MarkerTake& take, std::size_t marker, const std::vector<MateSetChoice>& sets,
                           std::size_t first, std::size_t end, std::size_t w0, std::size_t w1,
                           const RigidSegmentFillOptions& options, FillSamples& out) {
    const std::size_t count = std::min(sets.size(), std::max<std::size_t>(options.mate_sets, 1));
    const auto len = Eigen::Index(end - first);
    Eigen::Matrix3Xd sum = Eigen::Matrix3Xd::Zero(3, len);
    Eigen::RowVectorXd weight = Eigen::RowVectorXd::Zero(len);
    constexpr double kFloor = 1e-5;  // 10 um: no infinite weight
    double best = std::numeric_limits<double>::infinity();
    auto add = [&](const Eigen::Matrix3Xd& lab, double validation_rms_m, bool where_bridged) {
        const double e = std::max(validation_rms_m, kFloor);
        const double w = 1.0 / (e * e);
        for (Eigen::Index i = 0; i < len; ++i) {
            if (!lab.col(i).allFinite() || (where_bridged && !(weight[i] > 0.0))) continue;
            sum.col(i) += w * lab.col(i);
            weight[i] += w;
        }
    };
    // members_share_setting: the first bridge's neighbour count and edge setting serve every later
    // member (their own search of the grid is most of a bridge's cost).
    LocalTrackBridge first_setting;
    bool have_first = false;
    auto member = [&](const std::vector<std::size_t>& mates, const RigidSegmentFillOptions& o, bool only_if_best) {
        const bool reuse = options.members_share_setting && have_first;
        const LabBridge b =
            regression_bridge(take, marker, mates, first, end, w0, w1, o, reuse ? &first_setting : nullptr);
        if (!have_first) first_setting = b.setting, have_first = true;
        if (only_if_best && !(b.validation_rms_m < best)) return;
        add(b.lab, b.validation_rms_m, false);
        best = std::min(best, b.validation_rms_m);
    };
    for (std::size_t s = 0; s < count; ++s) member(sets[s].mates, options, false);
    // With shared settings the raw-pose member joins only where it validates better than every
    // mate set: on skin markers the raw pose's jitter makes it the worst member, and averaged in it
    // costs 0.01-0.02 mm (CMU 02_05 at 1 s: 2.502 against 2.49 mm); where the mates are rigid with
    // the marker (synthesized takes) it validates best and carries the fill.
    if (options.raw_pose_member && options.pose_cutoff_hz > 0.0 && !sets.empty()) {
        RigidSegmentFillOptions raw = options;
        raw.pose_cutoff_hz = 0.0;
        member(sets.front().mates, raw, options.members_share_setting);
    }
    // The centroid member covers the mates' frame turning wrong (skin sliding under the mates):
    // where a set rehearses at the floor the mates are rigid with the marker and need no second
    // opinion; it fills only frames a set bridged (whose mates fit a rigid pose, max_fit_rms_m).
    if (options.centroid_frame_member && !sets.empty() && best > kFloor) {
        const auto& mates = sets.front().mates;
        auto neighbours = regression_neighbours(take, marker, mates, first, end, w0, w1, options.max_neighbours);
        neighbours.insert(neighbours.begin(), mates.begin(), mates.end());
        const CentroidFrameBridge b =
            bridge_in_centroid_frame(take, marker, mates, neighbours, first, end, w0, w1, options.regression);
        add(b.lab, b.validation_rms_m, true);
    }
    Eigen::Matrix3Xd lab = Eigen::Matrix3Xd::Constant(3, len, std::numeric_limits<double>::quiet_NaN());
    for (Eigen::Index i = 0; i < len; ++i)
        if (weight[i] > 0.0) lab.col(i) = sum.col(i) / weight[i];
    collect_fill(out, first, lab);
}

}  // namespace

// fast, measured on the study (docs/capture-cleaning.md, "Fill quality"; CMU 02_05 and Plug-in
// Gait, 0.1-1 s gaps): the cost of a bridge is mostly its cross-validation over 9 neighbour counts,
// 4 ridge weights and 40 edge settings on 16 pseudo-gaps, repeated for each of the 6 members.
// Here only the first mate set searches the grid, a smaller one (5 neighbour counts and 2
// edge-median lengths: each within 0.03 mm of the whole list, alone on one set); the other 3 sets
// and the raw-pose member search only the ridge with its setting (they differ in their frame, not
// in how the marker moves in it), the raw-pose member joining only where it validates best; mate
// sets come from the 5 least spread mates (15 sets rehearsed instead of 70). The centroid member
// stays: of the members it is the largest gain per cost (0.11 mm at 1 s on CMU over one set).
RigidSegmentFillOptions rigid_fill_options(FillQuality quality) {
    RigidSegmentFillOptions o;
    if (quality == FillQuality::accurate) return o;
    o.members_share_setting = true;
    o.rehearsal_pool = 5;
    o.regression.neighbour_counts = {0, 2, 4, 8, 16};
    o.regression.edge_frames = {1, 5};
    return o;
}

const char* fill_quality_name(const RigidSegmentFillOptions& options) {
    if (options == rigid_fill_options(FillQuality::fast)) return "fast";
    if (options == rigid_fill_options(FillQuality::accurate)) return "accurate";
    return "custom";
}

ResolvedSegmentGroups resolve_segment_groups(const MarkerTake& take, const SegmentGroups& groups) {
    ResolvedSegmentGroups out;
    for (std::size_t g = 0; g < groups.size(); ++g) {
        const auto& names = groups[g];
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
        if (group.size() >= 2) {
            out.groups.push_back(std::move(group));
            out.source.push_back(g);
        }
    }
    return out;
}

namespace {

// The fill of one marker, computed from the take's measured samples only (no sample another
// marker's fill adds is ever read), so markers' fills do not depend on each other or their order.
FillSamples marker_fill(const MarkerTake& take, std::size_t marker, const ResolvedSegmentGroups& groups,
                        const RigidSegmentFillOptions& options) {
    FillSamples out;
    const std::size_t min_mates = std::max<std::size_t>(options.min_mates, 3);
    const std::size_t max_mates = std::max(options.max_mates, min_mates);
    std::vector<std::size_t> candidates = candidate_mates(marker, groups);
    if (options.mates_from_any_marker) {
        candidates.clear();
        for (std::size_t m = 0; m < take.marker_count(); ++m)
            if (m != marker) candidates.push_back(m);
    }
    if (candidates.size() < min_mates) return out;
    const std::size_t frames = take.frame_count();
    const std::size_t rank_window = frames_for(options.rank_window_s, take.rate_hz());
    const bool regression = options.local_fill == LocalFill::regression;
    const std::size_t local_window = std::max<std::size_t>(
        frames_for(regression ? options.train_window_s : options.local_window_s, take.rate_hz()), 1);
    const auto fill = regression ? &fill_run_by_regression : &fill_run;
    const double min_gap_frames = options.min_gap_s * take.rate_hz();
    for (const auto& g : find_gaps(take, marker)) {
        if (double(g.count) < min_gap_frames) continue;
        const std::size_t r0 = g.first > rank_window ? g.first - rank_window : 0;
        const std::size_t r1 = std::min(frames, g.end() + rank_window);
        const auto ranked = rank_mates_by_rigidity(take, marker, candidates, r0, r1, std::min<std::size_t>(10, rank_window),
                                                   options.max_distance_sd_m);
        if (ranked.size() < min_mates) continue;
        const std::size_t w0 = g.first > local_window ? g.first - local_window : 0;
        const std::size_t w1 = std::min(frames, g.end() + local_window);
        // Mates measured throughout the gap: the set that best carries the marker next to the gap.
        std::vector<std::size_t> pool;
        for (const RankedMate& r : ranked) {
            bool throughout = true;
            for (std::size_t f = g.first; f < g.end() && throughout; ++f) throughout = measured(take, f, r.marker);
            if (throughout) pool.push_back(r.marker);
        }
        if (options.choose_by_prediction && pool.size() >= min_mates) {
            const auto sets = rank_mate_sets_by_prediction(take, marker, pool, g.first, g.end(),
                                                           std::min(g.count, rank_window), min_mates, max_mates,
                                                           std::max(options.rehearsal_pool, min_mates));
            if (!sets.empty()) {
                const bool members = options.mate_sets > 1 || options.raw_pose_member || options.centroid_frame_member;
                if (regression && members)
                    fill_by_mate_ensemble(take, marker, sets, g.first, g.end(), w0, w1, options, out);
                else
                    fill(take, marker, sets.front().mates, g.first, g.end(), w0, w1, options, out);
                continue;
            }
        }
        // Otherwise runs of gap frames carried by the same mates (the set changes when a mate is lost).
        std::size_t f = g.first;
        while (f < g.end()) {
            const auto mates = mates_at(take, f, ranked, max_mates);
            std::size_t e = f + 1;
            while (e < g.end() && mates_at(take, e, ranked, max_mates) == mates) ++e;
            if (mates.size() >= min_mates) fill(take, marker, mates, f, e, w0, w1, options, out);
            f = e;
        }
    }
    return out;
}

std::size_t write_fill(MarkerTake& take, std::size_t marker, const FillSamples& samples) {
    for (const auto& [f, p] : samples) {
        take.at(f, marker) = p;
        take.mark_filled(f, marker);
    }
    return samples.size();
}

}  // namespace

std::size_t rigid_segment_fill_marker(MarkerTake& take, std::size_t marker, const ResolvedSegmentGroups& groups,
                                      const RigidSegmentFillOptions& options) {
    return write_fill(take, marker, marker_fill(take, marker, groups, options));
}

RigidSegmentFillReport rigid_segment_fill(MarkerTake& take, const SegmentGroups& groups,
                                          const RigidSegmentFillOptions& options, std::size_t threads) {
    const ResolvedSegmentGroups resolved = resolve_segment_groups(take, groups);
    RigidSegmentFillReport report;
    report.unknown_markers = resolved.unknown_markers;
    // Each marker's fill reads the take's measured samples only, so the markers are filled side by
    // side against the unchanged take and written afterwards: the result is the same for any
    // number of threads (and the same as one marker after the other).
    const std::size_t markers = take.marker_count();
    std::vector<FillSamples> fills(markers);
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    std::mutex failure_lock;
    auto work = [&] {
        for (std::size_t m; (m = next.fetch_add(1)) < markers;) {
            try {
                fills[m] = marker_fill(take, m, resolved, options);
            } catch (...) {
                const std::lock_guard<std::mutex> hold(failure_lock);
                if (!failure) failure = std::current_exception();
            }
        }
    };
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < std::min(threads, markers); ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
    for (std::size_t m = 0; m < markers; ++m) report.filled += write_fill(take, m, fills[m]);
    return report;
}

}  // namespace mimic::capture
