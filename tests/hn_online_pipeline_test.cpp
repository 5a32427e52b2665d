// The online human pipeline (src/hn/online_human_pipeline.hpp) on the CMU walk (41 markers): it is
// exactly the causal stages composed, stays within the low-pass lag of the offline HN model, and
// does not allocate per frame.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

#include "formats/c3d_reader.hpp"
#include "malloc_counter.hpp"
#include "src/capture/butterworth.hpp"
#include "src/capture/kalman_gap_fill.hpp"
#include "src/hn/hn_take.hpp"
#include "src/hn/online_human_pipeline.hpp"
#include "test_support.hpp"

using namespace mimic;

namespace {

// The offline take gives the two calibrations a live session would take from its standing start.
// Not movable: the HN builder points at the offline take's marker set.
struct OnlineFixture {
    explicit OnlineFixture(const std::string& path)
        : raw(read_c3d(path)), offline(hn::build_human_take(raw)), hn(offline.marker_set) {
        hn.calibrate_neutral(offline.markers, offline.calibration.stand_begin, offline.calibration.stand_end);
    }
    OnlineFixture(const OnlineFixture&) = delete;
    OnlineFixture& operator=(const OnlineFixture&) = delete;
    MarkerTake raw;
    hn::HumanTake offline;
    hn::HnBuilder hn;
};

std::vector<hn::HnFrame> stream(hn::OnlineHumanPipeline& pipeline, const MarkerTake& take) {
    std::vector<hn::HnFrame> out(take.frame_count());
    const std::size_t n = take.marker_count() * 3;
    for (std::size_t f = 0; f < take.frame_count(); ++f) pipeline.step({&take.positions()[f * n], n}, out[f]);
    return out;
}

}  // namespace

TEST(OnlineHumanPipeline, IsTheCausalStagesComposed) {
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file("mocap/cmu_02_05.c3d"));
    const OnlineFixture fx(path);
    // A 0.05 s gap (predicted through) and a 0.5 s gap (predicted for 0.1 s, then missing) in the
    // left wrist, on top of the take's own gaps.
    MarkerTake raw = fx.raw;
    const auto lwra = std::size_t(raw.find("LWRA"));
    for (std::size_t f = 600; f < 606; ++f) raw.set_missing(f, lwra);
    for (std::size_t f = 1000; f < 1060; ++f) raw.set_missing(f, lwra);

    hn::OnlineHumanPipeline pipeline(raw.marker_count(), raw.rate_hz(), fx.offline.calibration, fx.hn);
    const auto online = stream(pipeline, raw);

    MarkerTake causal = raw;
    capture::kalman_fill(causal);
    capture::causal_lowpass(causal);
    hn::apply_calibration(fx.offline.calibration, causal);
    hn::HnBuilder builder = fx.hn;  // the same neutral calibration
    std::vector<hn::HnFrame> reference(causal.frame_count());
    for (std::size_t f = 0; f < causal.frame_count(); ++f)
        builder.step(&causal.positions()[f * causal.marker_count() * 3], reference[f]);
    ASSERT_EQ(online.size(), 1854u);
    std::size_t invalid_hands = 0;
    for (std::size_t f = 0; f < online.size(); ++f) {
        ASSERT_EQ(online[f].valid, reference[f].valid) << f;
        for (std::size_t e = 0; e < hn::kHnElementCount; ++e)
            if (online[f].is_valid(hn::HnElement(e))) {
                ASSERT_LT((online[f].value[e] - reference[f].value[e]).norm(), 1e-12) << f << " " << e;
            }
        invalid_hands += !online[f].is_valid(hn::HnElement::left_hand);
    }
    // The left hand is lost only where the Kalman bound ran out: 60 - 12 frames of the long gap.
    EXPECT_EQ(invalid_hands, 48u);
    EXPECT_TRUE(online[603].is_valid(hn::HnElement::left_hand));
    EXPECT_FALSE(online[1030].is_valid(hn::HnElement::left_hand));

    // reset() starts the stream over: the same output again.
    pipeline.reset();
    const auto again = stream(pipeline, raw);
    for (std::size_t f = 0; f < online.size(); f += 97)
        for (std::size_t e = 0; e < hn::kHnElementCount; ++e)
            if (online[f].is_valid(hn::HnElement(e))) {
                EXPECT_EQ(online[f].value[e], again[f].value[e]);
            }

    std::vector<double> short_frame(9);
    hn::HnFrame out;
    EXPECT_THROW(pipeline.step(short_frame, out), std::invalid_argument);
}

TEST(OnlineHumanPipeline, FollowsTheOfflineModelWithinTheFilterLag) {
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file("mocap/cmu_02_05.c3d"));
    const OnlineFixture fx(path);
    hn::OnlineHumanPipeline pipeline(fx.raw.marker_count(), fx.raw.rate_hz(), fx.offline.calibration, fx.hn);
    const auto online = stream(pipeline, fx.raw);
    // Skip the first 0.5 s (the causal filter settles) and compare with the zero-phase offline model.
    double hand_sq = 0.0, head_angle = 0.0;
    std::size_t n = 0;
    for (std::size_t f = 60; f < online.size(); ++f) {
        const hn::HnFrame &a = online[f], &b = fx.offline.hn[f];
        if (!a.is_valid(hn::HnElement::right_hand) || !b.is_valid(hn::HnElement::right_hand)) continue;
        hand_sq += (a[hn::HnElement::right_hand] - b[hn::HnElement::right_hand]).squaredNorm();
        head_angle += std::acos(std::clamp(a[hn::HnElement::head_forward].dot(b[hn::HnElement::head_forward]), -1.0, 1.0));
        ++n;
    }
    ASSERT_GT(n, 1700u);
    const double hand_rms = std::sqrt(hand_sq / double(n)), head_mean_deg = head_angle / double(n) * 180.0 / std::numbers::pi;
    std::printf("online vs offline: right hand %.1f mm RMS, head forward %.2f deg mean\n", hand_rms * 1e3, head_mean_deg);
    // The causal 6 Hz low-pass lags by about 37 ms: at walking speed (1.4 m/s) the hands trail the
    // offline (zero-phase) model by 59 mm RMS; the head direction, which changes slowly, by 1.1 deg.
    EXPECT_GT(hand_rms, 0.040);
    EXPECT_LT(hand_rms, 0.070);
    EXPECT_LT(head_mean_deg, 1.5);
}

TEST(OnlineHumanPipeline, DoesNotAllocatePerFrame) {
#ifndef MIMIC_COUNT_MALLOC
    GTEST_SKIP() << "malloc is not counted under AddressSanitizer";
#else
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file("mocap/cmu_02_05.c3d"));
    const OnlineFixture fx(path);
    hn::OnlineHumanPipeline pipeline(fx.raw.marker_count(), fx.raw.rate_hz(), fx.offline.calibration, fx.hn);
    const std::size_t n = fx.raw.marker_count() * 3;
    hn::HnFrame out;
    const long before = g_allocations.load();
    for (std::size_t f = 0; f < fx.raw.frame_count(); ++f) pipeline.step({&fx.raw.positions()[f * n], n}, out);
    pipeline.reset();
    EXPECT_EQ(g_allocations.load() - before, 0);
#endif
}
