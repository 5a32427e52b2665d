// The gap-filling study of issue 3, shared by tests/capture_gap_fill_test.cpp (which asserts its
// targets) and tests/bench/bench_gap_fill.cpp (which prints the table of docs/capture-cleaning.md):
// gaps of 0.1, 0.25, 0.5 and 1.0 s cut at random (fixed seed) from the markers seen in every frame,
// refilled by each method and compared with the removed samples.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "src/capture/gap_fill_evaluation.hpp"
#include "src/capture/gap_runs.hpp"
#include "src/capture/interpolation_gap_fill.hpp"
#include "src/capture/kalman_gap_fill.hpp"
#include "src/capture/rigid_segment_fill.hpp"
#include "src/capture/rts_gap_fill.hpp"
#include "src/hn/hn_take.hpp"

namespace mimic::test {

struct GapFillStudyRow {
    double gap_s = 0.0;
    std::string method;
    capture::GapFillScore score;
};

inline constexpr double kStudyGapsS[] = {0.1, 0.25, 0.5, 1.0};
inline constexpr std::size_t kStudyGapsPerMarker = 5;
inline constexpr std::size_t kStudyMarginFrames = 12;  // 0.1 s of data on both sides of every gap
inline constexpr std::uint64_t kStudySeed = 20261214;

// Rows per gap length: "kalman", "rts", "linear", "spline" on all trials; "rigid" and, for
// comparison on the same gaps, "rigid-one-set" (the regression bridge of the best-rehearsed mate
// set alone, not the average over several sets), "rigid-linear" (the local track bridged straight, the rigid fill
// before the regression bridge) and "rts@rigid" on the trials where three segment mates stay visible;
// "pipeline" (build_human_take's cleaning: rigid where three mates are measured, then RTS) on all
// trials.
inline std::vector<GapFillStudyRow> run_gap_fill_study(const MarkerTake& take, const capture::SegmentGroups& groups) {
    using namespace capture;
    std::vector<GapFillStudyRow> rows;
    const auto markers = fully_visible_markers(take);
    const auto resolved = resolve_segment_groups(take, groups);
    KalmanGapFillOptions kalman;
    kalman.max_gap_s = 1.0;  // the study's longest gap: predict all of it
    for (double gap_s : kStudyGapsS) {
        const std::size_t frames = frames_for(gap_s, take.rate_hz());
        const auto trials = plan_gap_trials(take, markers, frames, kStudyGapsPerMarker, kStudyMarginFrames,
                                            kStudySeed + frames);
        std::vector<GapTrial> with_mates;
        for (const auto& t : trials)
            if (mates_visible_throughout(take, t, resolved, 3)) with_mates.push_back(t);
        auto add = [&](const char* name, const std::vector<GapTrial>& ts, const MarkerFiller& fill) {
            rows.push_back({gap_s, name, score_gap_fill(take, ts, fill)});
        };
        add("kalman", trials, [&](MarkerTake& t, std::size_t m) { kalman_fill_marker(t, m, kalman); });
        add("rts", trials, [](MarkerTake& t, std::size_t m) { rts_fill_marker(t, m); });
        add("linear", trials, [](MarkerTake& t, std::size_t m) { linear_fill_marker(t, m); });
        add("spline", trials, [](MarkerTake& t, std::size_t m) { cubic_spline_fill_marker(t, m); });
        add("rigid", with_mates, [&](MarkerTake& t, std::size_t m) { rigid_segment_fill_marker(t, m, resolved); });
        RigidSegmentFillOptions one_set;  // the best-rehearsed mate set alone (session 4's fill)
        one_set.mate_sets = 1;
        add("rigid-one-set", with_mates, [&](MarkerTake& t, std::size_t m) { rigid_segment_fill_marker(t, m, resolved, one_set); });
        RigidSegmentFillOptions straight;
        straight.local_fill = LocalFill::linear;
        add("rigid-linear", with_mates, [&](MarkerTake& t, std::size_t m) { rigid_segment_fill_marker(t, m, resolved, straight); });
        add("rts@rigid", with_mates, [](MarkerTake& t, std::size_t m) { rts_fill_marker(t, m); });
        // What build_human_take does (CleaningOptions defaults): rigid where three mates are
        // measured, RTS for the rest.
        add("pipeline", trials, [&](MarkerTake& t, std::size_t m) {
            rigid_segment_fill_marker(t, m, resolved, CleaningOptions{}.rigid);
            rts_fill_marker(t, m, CleaningOptions{}.gap_fill);
        });
    }
    return rows;
}

inline const GapFillStudyRow* find_row(const std::vector<GapFillStudyRow>& rows, double gap_s, const std::string& method) {
    for (const auto& r : rows)
        if (r.gap_s == gap_s && r.method == method) return &r;
    return nullptr;
}

inline void print_gap_fill_study(const std::string& title, const std::vector<GapFillStudyRow>& rows) {
    std::printf("\n%s\n\n| gap (s) | method | gaps | RMS (mm) | max (mm) | unfilled samples |\n", title.c_str());
    std::printf("|---|---|---|---|---|---|\n");
    for (const auto& r : rows)
        std::printf("| %.2f | %s | %zu | %.2f | %.1f | %zu |\n", r.gap_s, r.method.c_str(), r.score.trials,
                    r.score.rms_m * 1e3, r.score.max_m * 1e3, r.score.unfilled);
}

}  // namespace mimic::test
