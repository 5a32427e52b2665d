// The gap-filling study of issue 3, shared by tests/capture_gap_fill_test.cpp (which asserts its
// targets) and tests/bench/bench_gap_fill.cpp (which prints the table of docs/capture-cleaning.md):
// gaps of 0.1, 0.25, 0.5 and 1.0 s cut at random (fixed seed) from the markers seen in every frame,
// refilled by each method and compared with the removed samples.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "src/capture/gap_fill_evaluation.hpp"
#include "src/capture/segment_rigidity.hpp"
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

// Rows per gap length: "kalman", "rts", "linear", "spline" on all trials; "rigid" (the pipeline's
// segment fill, FillQuality::fast) and, for comparison on the same gaps, "rigid-accurate"
// (FillQuality::accurate: the bridges of several mate sets and members averaged), "rigid-one-set"
// (the accurate bridge of the best-rehearsed mate set alone, no members), "rigid-linear" (the local
// track bridged straight, the rigid fill before the regression bridge) and "rts@rigid" on the trials
// where three segment mates stay visible; "pipeline" (build_human_take's cleaning: rigid where three
// mates are measured, then RTS) on all trials.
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
        const RigidSegmentFillOptions fast = hn::CleaningOptions{}.rigid;
        add("rigid", with_mates, [&](MarkerTake& t, std::size_t m) { rigid_segment_fill_marker(t, m, resolved, fast); });
        const RigidSegmentFillOptions accurate = rigid_fill_options(FillQuality::accurate);
        add("rigid-accurate", with_mates,
            [&](MarkerTake& t, std::size_t m) { rigid_segment_fill_marker(t, m, resolved, accurate); });
        RigidSegmentFillOptions one_set = accurate;  // the best-rehearsed mate set alone (session 4's fill)
        one_set.mate_sets = 1;
        one_set.raw_pose_member = false;
        one_set.centroid_frame_member = false;
        add("rigid-one-set", with_mates, [&](MarkerTake& t, std::size_t m) { rigid_segment_fill_marker(t, m, resolved, one_set); });
        RigidSegmentFillOptions straight;
        straight.local_fill = LocalFill::linear;
        add("rigid-linear", with_mates, [&](MarkerTake& t, std::size_t m) { rigid_segment_fill_marker(t, m, resolved, straight); });
        add("rts@rigid", with_mates, [](MarkerTake& t, std::size_t m) { rts_fill_marker(t, m); });
        // What build_human_take does (CleaningOptions defaults): rigid where three mates are
        // measured, RTS for the rest.
        add("pipeline", trials, [&](MarkerTake& t, std::size_t m) {
            rigid_segment_fill_marker(t, m, resolved, hn::CleaningOptions{}.rigid);
            rts_fill_marker(t, m, hn::CleaningOptions{}.gap_fill);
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

// How rigid each segment group of four or more markers is (capture::segment_rigidity), next to
// the rigid fill's error on that marker's `gap_s` study gaps: the context of the 2 mm target in
// docs/capture-cleaning.md ("Where the 2 mm target stands").
inline void print_segment_rigidity(const MarkerTake& take, const capture::SegmentGroups& groups,
                                   const std::vector<std::string>& group_names, double gap_s) {
    using namespace capture;
    const auto resolved = resolve_segment_groups(take, groups);
    const std::size_t frames = frames_for(gap_s, take.rate_hz());
    const auto trials = plan_gap_trials(take, fully_visible_markers(take), frames, kStudyGapsPerMarker,
                                        kStudyMarginFrames, kStudySeed + frames);
    std::printf("\n| segment | frames | marker | off rigid (mm) | frame to frame (mm) | one fixed shape (mm) "
                "| rigid fill, %.2f s gaps (mm) |\n",
                gap_s);
    std::printf("|---|---|---|---|---|---|---|\n");
    double body_sq = 0.0, fill_sq = 0.0;
    std::size_t body_n = 0, fill_n = 0;
    for (const auto& segment : segment_rigidity(take, resolved)) {
        for (const auto& m : segment.markers) {
            std::vector<GapTrial> own;
            for (const auto& t : trials)
                if (t.marker == m.marker && mates_visible_throughout(take, t, resolved, 3)) own.push_back(t);
            const RigidSegmentFillOptions pipeline = hn::CleaningOptions{}.rigid;
            const auto score = score_gap_fill(take, own, [&](MarkerTake& t, std::size_t marker) {
                rigid_segment_fill_marker(t, marker, resolved, pipeline);
            });
            std::printf("| %s | %zu | %s | %.2f | %.2f | %.2f | ", group_names[segment.group].c_str(), segment.frames,
                        take.names()[m.marker].c_str(), m.rms_m * 1e3, m.frame_to_frame_m * 1e3,
                        m.leave_one_out_m * 1e3);
            if (own.empty()) std::printf("- |\n");
            else std::printf("%.2f |\n", score.rms_m * 1e3);
            body_sq += m.leave_one_out_m * m.leave_one_out_m * double(segment.frames);
            body_n += segment.frames;
            fill_sq += score.rms_m * score.rms_m * double(score.samples);
            fill_n += score.samples;
        }
    }
    if (body_n > 0 && fill_n > 0)
        std::printf("\nAll these markers: one fixed shape %.2f mm RMS, rigid fill %.2f mm RMS\n",
                    1e3 * std::sqrt(body_sq / double(body_n)), 1e3 * std::sqrt(fill_sq / double(fill_n)));
}

}  // namespace mimic::test
