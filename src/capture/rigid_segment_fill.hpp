// Rigid-segment gap filling, as capture suites do it ("rigid body fill" in Vicon Nexus, "cluster
// fill" elsewhere): markers on one body segment keep their mutual distances, so a lost marker is
// rebuilt from its visible segment mates. Its coordinates in the mates' frame are taken from the
// frames nearest the gap where all of them are seen (a least-squares rigid fit, rigid_fit.hpp),
// and it is placed in each gap frame by the rigid motion of the mates since then. Frames before
// and after the gap each give a placement; they are blended linearly across the gap, which also
// follows the slow drift of skin markers over the segment.
//
// Segment groups are data (marker names per segment, a marker may sit in several groups, e.g. a
// joint marker on both adjacent segments); the marker-set profiles provide them. Names the take
// does not have are reported, not fatal: marker sets vary between labs.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "formats/marker_take.hpp"

namespace mimic::capture {

using SegmentGroups = std::vector<std::vector<std::string>>;

struct RigidSegmentFillOptions {
    // Three non-collinear points define a rigid frame; fewer cannot (a rotation is unknown).
    std::size_t min_mates = 3;
    // Reference frames taken on each side of a gap; their placements are averaged. Skin markers
    // deform the "rigid" segment slowly (the head markers of the CMU take change their mutual
    // distances by 1.6-2.9 mm standard deviation), so the frame nearest the gap is the best
    // reference: averaging 5 or 20 frames was worse on both real takes (docs/capture-cleaning.md);
    // more only helps on noisy data.
    std::size_t reference_frames = 1;
    // A reference whose mates do not fit the current mates within this residual means the
    // "segment" is not rigid there (a mislabel or a soft-tissue swing): it is not used.
    double max_fit_rms_m = 0.01;
    // Gaps shorter than this are left to the temporal fills: over a short gap the RTS smoother is
    // more exact than a skin-marker segment (CMU 0.1 s: 1.9 mm vs 3.1 mm), over a long one the
    // segment wins by far (CMU 1 s: 13 mm vs 89 mm). 0: every gap.
    double min_gap_s = 0.0;
};

// Segment groups as marker indices into one take.
struct ResolvedSegmentGroups {
    std::vector<std::vector<std::size_t>> groups;
    std::vector<std::string> unknown_markers;  // group names absent from the take
};
ResolvedSegmentGroups resolve_segment_groups(const MarkerTake& take, const SegmentGroups& groups);

struct RigidSegmentFillReport {
    std::size_t filled = 0;
    std::vector<std::string> unknown_markers;
};

// Fills the gaps of every marker it can; samples without enough visible mates stay missing.
// Mates and references are measured samples only (visible and not marked filled), so a marker
// rebuilt here never serves to rebuild another one.
RigidSegmentFillReport rigid_segment_fill(MarkerTake& take, const SegmentGroups& groups,
                                          const RigidSegmentFillOptions& options = {});
std::size_t rigid_segment_fill_marker(MarkerTake& take, std::size_t marker, const ResolvedSegmentGroups& groups,
                                      const RigidSegmentFillOptions& options = {});

}  // namespace mimic::capture
