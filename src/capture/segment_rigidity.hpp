// How rigid a take's segments are: for `mimic inspect` (which markers wobble on their segment)
// and for the gap-filling study (docs/capture-cleaning.md, "How rigid the segments are").
#pragma once

#include <cstddef>
#include <vector>

#include "formats/marker_take.hpp"
#include "rigid_segment_fill.hpp"

namespace mimic::capture {

// How far the markers of each segment group stray from a rigid body over the take: the group's
// mean shape (generalised Procrustes, Gower 1975: fit every frame onto the current mean shape,
// average, repeat) is moved onto each frame where all its markers are measured by the
// least-squares rigid fit, and each marker's distance from its place there is taken. This is the
// error a rigid-body model of the group starts from: soft tissue, a loose cap, a marker across a
// joint, and the cameras' noise. `frame_to_frame_m` is the RMS of that deviation's change from one
// frame to the next over sqrt(2): the part that changes every frame (white measurement noise),
// which no fill can predict. `leave_one_out_m` is a rigid body of one fixed shape: the marker
// placed by the rigid fit of the mean shape's other markers onto theirs, in every frame, against
// where it was measured (how much the shape changes as seen from the others; not a fill, the
// shape is learnt on every frame); 0 in a group of three, whose other two cannot place it. Groups
// with fewer than `min_markers` markers (at least 3) are left out, and so are groups whose markers
// are measured together in fewer than two frames.
struct MarkerRigidity {
    std::size_t marker = 0;
    double rms_m = 0.0;
    double frame_to_frame_m = 0.0;
    double leave_one_out_m = 0.0;
};
struct SegmentRigidity {
    std::size_t group = 0;   // index into ResolvedSegmentGroups::groups
    std::size_t frames = 0;  // frames where all its markers are measured
    std::vector<MarkerRigidity> markers;
};
std::vector<SegmentRigidity> segment_rigidity(const MarkerTake& take, const ResolvedSegmentGroups& groups,
                                              std::size_t min_markers = 4);

}  // namespace mimic::capture
