// Prints the gap-filling table of docs/capture-cleaning.md (issue 3): RMS and max error of the
// Kalman (online), RTS (offline), rigid-segment, linear and cubic-spline fills against the truth
// on gaps cut from the real CMU and Plug-in Gait takes. Not a timing benchmark: a reproducible
// study (fixed seed), run as `build/dev/tests/bench_gap_fill`.
#include <cstdio>
#include <exception>

#include "formats/c3d_reader.hpp"
#include "tests/capture_gap_fill_study.hpp"
#include "tests/capture_marker_groups.hpp"
#include "tests/test_support.hpp"

int main() {
    struct Take {
        const char* file;
        const char* marker_set;
    };
    const Take takes[] = {{"mocap/cmu_02_05.c3d", "cmu41"}, {"mocap/pig_movement_trial.c3d", "plug_in_gait"}};
    int status = 0;
    for (const auto& t : takes) {
        const std::string path = mimic::test::data_file(t.file);
        if (path.empty()) {
            std::printf("skipped %s: not found under %s\n", t.file, mimic::test::data_dir().c_str());
            continue;
        }
        try {
            const mimic::MarkerTake take = mimic::read_c3d(path);
            const auto visible = mimic::capture::fully_visible_markers(take);
            char title[256];
            std::snprintf(title, sizeof title, "%s: %zu frames at %.0f Hz, %zu of %zu markers seen in every frame",
                          t.file, take.frame_count(), take.rate_hz(), visible.size(), take.marker_count());
            const auto groups = mimic::test::profile_segment_groups(t.marker_set);
            mimic::test::print_gap_fill_study(title, mimic::test::run_gap_fill_study(take, groups));
            mimic::test::print_segment_rigidity(take, groups, mimic::test::profile_segment_names(t.marker_set), 1.0);
        } catch (const std::exception& e) {
            std::printf("%s: %s\n", t.file, e.what());
            status = 1;
        }
    }
    return status;
}
