// Rigid-segment gap filling, as capture suites do it ("rigid body fill" in Vicon Nexus, "cluster
// fill" elsewhere): markers on one body segment keep their mutual distances, so a lost marker is
// rebuilt from its visible segment mates. The mates are chosen from the data (those whose distance
// to the marker varies least, segment_mates.hpp); the marker's coordinates in the mates' frame
// (a least-squares rigid fit per frame, rigid_fit.hpp) are bridged across the gap (by default
// predicted from the neighbouring markers' coordinates in the same frame, learnt on the take's own
// frames: local_track_regression.hpp), and carried back into the lab by the mates' motion in each
// gap frame.
//
// Segment groups are data (marker names per segment, a marker may sit in several groups, e.g. a
// joint marker on both adjacent segments); the marker-set profiles provide them. Names the take
// does not have are reported, not fatal: marker sets vary between labs.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "formats/marker_take.hpp"
#include "local_track_regression.hpp"

namespace mimic::capture {

using SegmentGroups = std::vector<std::vector<std::string>>;

// How much work the fill spends per gap (docs/capture-cleaning.md, "Fill quality"). accurate: the
// bridges of the 4 best-rehearsed mate sets, a raw-pose and a centroid-frame member averaged, each
// with its own cross-validation over the whole grid (about 40 ms of CPU per gap); fast, the
// pipeline's default: the same members, but only the first searches the grid (a smaller one) and
// the others reuse its setting, for 0.0-0.10 mm on the study (issue 15: cleaning dominated the
// retargeting of gappy takes).
enum class FillQuality { fast, accurate };

// How the marker's coordinates in its mates' frame are bridged across the gap (they move slowly:
// skin sliding over the segment). Linear: between the two nearest samples; spline: the natural
// cubic spline through the samples of local_window_s on both sides; regression: predicted from
// the neighbouring markers' coordinates in the same frame (marker intercorrelation,
// local_track_regression.hpp), the edge residuals blended out.
enum class LocalFill { linear, spline, smoothed_spline, regression };

struct RigidSegmentFillOptions {
    // Three non-collinear points define a rigid frame; fewer cannot (a rotation is unknown).
    std::size_t min_mates = 3;
    // The mates are the candidates (the marker's segment groups) whose distances to the marker
    // vary least over rank_window_s on each side of the gap (segment_mates.hpp); the best
    // max_mates measured in a gap frame carry it. Candidates whose distance spread exceeds
    // max_distance_sd_m are not on its rigid body and never used.
    std::size_t max_mates = 4;
    double rank_window_s = 1.0;
    // 5 cm: the regression bridge (below) follows a mate set that is not quite rigid, so a foot
    // marker with two foot mates may take a shank marker as the third (2 cm left 90 of the 195
    // Plug-in Gait study gaps to the smoother; docs/capture-cleaning.md).
    double max_distance_sd_m = 0.05;
    // Among the mates measured throughout a gap, pick the set (3..max_mates) that best predicts
    // the marker on the frames next to the gap (segment_mates.hpp); off: the max_mates least spread.
    bool choose_by_prediction = true;
    // Candidates: the marker's segment groups, or (true) every marker of the take.
    bool mates_from_any_marker = true;
    // The marker is expressed in its mates' frame on the frames around the gap, that local track is
    // bridged (local_fill), and the bridge is carried back by the mates' rigid motion: the fill
    // meets the measured samples at both ends and follows the skin's slow slide. A gap with one
    // side only (start or end of the take) holds the nearest local position.
    LocalFill local_fill = LocalFill::regression;
    double local_window_s = 0.25;
    // regression: learnt on train_window_s on each side of the gap, from up to max_neighbours
    // markers measured throughout the gap (nearest to the marker first, mates excluded).
    double train_window_s = 5.0;
    std::size_t max_neighbours = 16;
    LocalTrackRegressionOptions regression;
    // regression: the bridges of this many best-rehearsed mate sets are averaged, weighted by
    // 1 / (cross-validated error)^2 (1 and no member below: the best-rehearsed set alone). Each set
    // costs one bridge; 4 sets gain about two thirds of what 8 do, 16 no more than 8
    // (docs/capture-cleaning.md).
    std::size_t mate_sets = 4;
    double local_cutoff_hz = 6.0;  // smoothed_spline: low-pass of the local track
    // A frame whose mates do not fit the reference pose within this residual means the "segment"
    // is not rigid there (a mislabel or a soft-tissue swing): it is not used.
    double max_fit_rms_m = 0.05;
    // Gaps shorter than this are left to the temporal fills. 0: every gap.
    double min_gap_s = 0.0;
    // regression: one more member of the average, the marker bridged relative
    // to the best-rehearsed set's centroid, regressed on those mates and the neighbours
    // (centroid_frame_bridge.hpp): its errors are not the mates' frame rotation's.
    bool centroid_frame_member = true;
    // The mates' pose is fitted to their tracks low-passed over the window (zero-phase
    // Butterworth, this cutoff; 0: each frame's raw samples). The per-frame fit carries the mates'
    // jitter, amplified by the lever arm to the marker, into the whole fill; the smoothed pose is
    // only a reference frame (the marker and its neighbours are expressed in it as measured, so
    // the bridge still meets the measured samples at both gap ends). 8 Hz: a sweep of 2.5-20 Hz
    // on both study takes (CMU 02_05 gains about 0.1 mm at every length from 6 to 12 Hz, Plug-in
    // Gait is indifferent there; at 4 Hz and below the segment's real motion is lost from the
    // pose and both takes get worse, by up to 0.6 mm at 1 s).
    double pose_cutoff_hz = 8.0;
    // Each mate weighs 1 / (s^2 + floor^2) in the pose fit, s the standard deviation of its
    // distance to the marker over the window's frames where both are measured: a mate that slides
    // against the marker (across a joint, on loose skin) turns the frame less. With two mates
    // rigid with the marker and a third across a joint (the CMU foot: HEE, TOE, MT5 and the ankle)
    // the frame then follows the two, and the third only sets the turn about their axis.
    // 0: all mates alike. 0.5 mm: on CMU 02_05 0.01-0.04 mm better at every length, Plug-in Gait
    // within 0.02 mm either way (docs/capture-cleaning.md).
    double mate_weight_floor_m = 0.5e-3;
    // regression: the best-rehearsed set once more with the pose fitted to the
    // mates as measured (pose_cutoff_hz off), one more member of the average. Where the mates are
    // rigid with the marker (a rigid cluster, synthesized markers) the smoothed pose is the only
    // error left and this member rehearses at the floor, so it carries the fill: 0.5 s gaps in
    // markers synthesized on CMU 01_01 go from 1.14 to 0.33 mm (head, pelvis, thorax below
    // 0.01 mm). On skin markers the smoothed-pose members keep the weight.
    bool raw_pose_member = true;
    // Later members (mate sets, raw pose) reuse the neighbour count and edge setting the first
    // bridge's search chose and search only the ridge on their pseudo-gaps (giving their weight):
    // most of a bridge's cost is the search. The raw-pose member then joins only where it validates
    // best. The centroid member, another problem, keeps its own search (rigid_segment_fill.cpp).
    bool members_share_setting = false;
    // The mate sets rehearsed are drawn from this many least-spread mates measured throughout the
    // gap (every subset of 3..max_mates: 70 sets from 7).
    std::size_t rehearsal_pool = 7;

    bool operator==(const RigidSegmentFillOptions&) const = default;
};

// The options of each quality. The members' defaults above are the accurate ones (what the fill
// was before issue 15); CleaningOptions, and so every command, uses fast unless asked.
RigidSegmentFillOptions rigid_fill_options(FillQuality quality);
// Which preset `options` are, if either (describe_cleaning names it).
const char* fill_quality_name(const RigidSegmentFillOptions& options);

// Segment groups as marker indices into one take.
struct ResolvedSegmentGroups {
    std::vector<std::vector<std::size_t>> groups;
    // Per group, its index in the SegmentGroups given: groups with fewer than two markers in the
    // take are left out, so a group's position here is not its position there.
    std::vector<std::size_t> source;
    std::vector<std::string> unknown_markers;  // group names absent from the take
};
ResolvedSegmentGroups resolve_segment_groups(const MarkerTake& take, const SegmentGroups& groups);

struct RigidSegmentFillReport {
    std::size_t filled = 0;
    std::vector<std::string> unknown_markers;
};

// Fills the gaps of every marker it can; samples without enough visible mates stay missing.
// Mates and references are measured samples only (visible and not marked filled), so a marker
// rebuilt here never serves to rebuild another one, and the markers are filled on `threads`
// threads at once (0: one per hardware thread) with the same result for any count.
RigidSegmentFillReport rigid_segment_fill(MarkerTake& take, const SegmentGroups& groups,
                                          const RigidSegmentFillOptions& options = {}, std::size_t threads = 1);
std::size_t rigid_segment_fill_marker(MarkerTake& take, std::size_t marker, const ResolvedSegmentGroups& groups,
                                      const RigidSegmentFillOptions& options = {});

}  // namespace mimic::capture
