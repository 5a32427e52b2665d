// Which markers carry a lost marker through a gap: its segment mates, chosen from the data.
//
// A profile's segment groups say which markers sit on one body segment, but skin markers are not
// equally rigid: on the CMU take the head markers change their mutual distances by 1.6-2.9 mm
// (standard deviation) and the forearm marker FRM slides by 4 cm against the elbow. The mates that
// carry a marker best are those whose distances to it vary least around the gap, so the candidates
// (the marker's groups) are ranked by that spread, measured on the frames where both are seen.
#pragma once

#include <cstddef>
#include <vector>

#include "formats/marker_take.hpp"

namespace mimic::capture {

struct RankedMate {
    std::size_t marker = 0;
    double distance_sd_m = 0.0;  // standard deviation of |p_mate - p_marker| over the common frames
};

// Candidates ranked by the spread of their distance to `marker` over frames [begin, end) where
// both are measured (visible, not filled), least first. Candidates seen together with the marker
// in fewer than `min_common_frames` frames, or with a spread above `max_distance_sd_m`, are left
// out (not on the same rigid body as far as the data can tell).
std::vector<RankedMate> rank_mates_by_rigidity(const MarkerTake& take, std::size_t marker,
                                               const std::vector<std::size_t>& candidates, std::size_t begin,
                                               std::size_t end, std::size_t min_common_frames,
                                               double max_distance_sd_m);

}  // namespace mimic::capture

namespace mimic::capture {

struct MateSetChoice {
    std::vector<std::size_t> mates;  // empty: no set of min_mates could be scored
    double prediction_rms_m = 0.0;   // its error on the frames next to the gap
};

// The subset of `pool` (sizes min_mates..max_mates, drawn from its first `max_pool` entries) that
// best carries the marker over `horizon` frames next to the gap [gap_first, gap_end): on each side
// the marker is taken from the frame at the gap edge, moved with the set's rigid motion (rigid_fit)
// to frames up to `horizon` further out, and compared with where it was measured. This is the
// gap's own problem rehearsed on data the marker has, so it rewards sets that are both rigid with
// the marker and well spread around it (a short lever arm magnifies the rotation error).
// Every scored subset (as above), best first.
std::vector<MateSetChoice> rank_mate_sets_by_prediction(const MarkerTake& take, std::size_t marker,
                                                        const std::vector<std::size_t>& pool, std::size_t gap_first,
                                                        std::size_t gap_end, std::size_t horizon, std::size_t min_mates,
                                                        std::size_t max_mates, std::size_t max_pool = 7);

MateSetChoice choose_mates_by_prediction(const MarkerTake& take, std::size_t marker,
                                         const std::vector<std::size_t>& pool, std::size_t gap_first,
                                         std::size_t gap_end, std::size_t horizon, std::size_t min_mates,
                                         std::size_t max_mates, std::size_t max_pool = 7);

}  // namespace mimic::capture
