// Virtual markers on a skeleton take (mimic synth-markers): each marker of a placement
// (marker_placement.hpp) follows its carrying joint, p(t) = c(t) + R_c(t) * local. Real motion with
// ground truth: what gap filling, the HN model and the retargeting are checked against.
// Optional measurement noise (isotropic Gaussian, per coordinate) and gaps (samples removed),
// both reproducible from a seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "formats/marker_take.hpp"
#include "formats/skeleton_take.hpp"
#include "src/hn/marker_placement.hpp"
#include "src/hn/skeleton_map.hpp"

namespace mimic::hn {

// A run of missing samples of one marker: [start_s, start_s + duration_s).
struct SyntheticGap {
    std::string marker;        // label; empty for a random marker
    double start_s = -1.0;     // < 0: a random start
    double duration_s = 0.0;
};

struct SynthOptions {
    double noise_mm = 0.0;              // standard deviation per coordinate
    std::vector<SyntheticGap> gaps;
    std::uint64_t seed = 1;
};

// Parses --gaps: comma-separated items, each MARKER:START:DURATION (seconds) or
// random:COUNT:DURATION (COUNT gaps at random markers and times). FormatError("--gaps", ...) when
// wrong.
std::vector<SyntheticGap> parse_gap_spec(const std::string& spec);

// The markers of `placement` on every frame of `take` (the take's frame and rate; metres).
// Provenance: format "synthetic", file = the take's file.
MarkerTake synthesize_markers(const SkeletonTake& take, const SkeletonMap& map, const MarkerPlacement& placement,
                              const SynthOptions& options = {});

}  // namespace mimic::hn
