// Runs of missing samples of one marker: the unit every gap filler works on.
#pragma once

#include <cstddef>
#include <vector>

#include "formats/marker_take.hpp"

namespace mimic::capture {

// Frames [first, first + count) of one marker are missing. A gap touching frame 0 or the last
// frame has only one visible side: fillers treat it as extrapolation, not interpolation.
struct GapRun {
    std::size_t first = 0;
    std::size_t count = 0;
    bool at_start = false;
    bool at_end = false;
    bool interior() const { return !at_start && !at_end; }
    std::size_t end() const { return first + count; }
};

std::vector<GapRun> find_gaps(const MarkerTake& take, std::size_t marker);

// A sample a filler may build on: seen, and not reconstructed (by a filler, or by the software
// that wrote the file: MarkerTake::filled).
inline bool measured(const MarkerTake& take, std::size_t frame, std::size_t marker) {
    return take.visible(frame, marker) && !take.filled(frame, marker);
}

// Gap lengths in frames from seconds, at least 0 (shared by every filler's max-gap option).
std::size_t frames_for(double seconds, double rate_hz);

}  // namespace mimic::capture
