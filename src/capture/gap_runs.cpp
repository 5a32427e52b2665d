#include "gap_runs.hpp"

#include <cmath>

namespace mimic::capture {

std::vector<GapRun> find_gaps(const MarkerTake& take, std::size_t marker) {
    std::vector<GapRun> gaps;
    const std::size_t n = take.frame_count();
    std::size_t f = 0;
    while (f < n) {
        if (take.visible(f, marker)) {
            ++f;
            continue;
        }
        GapRun g;
        g.first = f;
        while (f < n && !take.visible(f, marker)) ++f;
        g.count = f - g.first;
        g.at_start = g.first == 0;
        g.at_end = f == n;
        gaps.push_back(g);
    }
    return gaps;
}

std::size_t frames_for(double seconds, double rate_hz) {
    if (!(seconds > 0.0) || !(rate_hz > 0.0)) return 0;
    // Round so that 0.25 s at 120 Hz is exactly 30 frames despite floating point.
    return static_cast<std::size_t>(std::llround(seconds * rate_hz));
}

}  // namespace mimic::capture
