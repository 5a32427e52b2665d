// Gap filling (src/capture): Kalman (online), RTS (offline), rigid-segment, linear and cubic
// spline fills, on synthetic takes with a known truth and on the real C3D takes (issue 3 targets).
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "capture_gap_fill_study.hpp"
#include "capture_marker_groups.hpp"
#include "capture_synthetic.hpp"
#include "formats/c3d_reader.hpp"
#include "test_support.hpp"
#include "src/capture/gap_fill_evaluation.hpp"
#include "src/capture/segment_rigidity.hpp"
#include "src/capture/gap_runs.hpp"
#include "src/capture/interpolation_gap_fill.hpp"
#include "src/capture/kalman_gap_fill.hpp"
#include "src/capture/measurement_noise.hpp"
#include "src/capture/rigid_fit.hpp"
#include "src/capture/rigid_segment_fill.hpp"
#include "src/capture/rts_gap_fill.hpp"
#include "src/capture/segment_mates.hpp"

using namespace mimic;
using namespace mimic::capture;

namespace {

// One marker on a parabola p(t) = p0 + v t + a t^2 / 2: the constant-acceleration model is exact.
MarkerTake parabola_take(std::size_t frames, double rate_hz) {
    MarkerTake take({"P"}, rate_hz, frames);
    const Eigen::Vector3d p0(0.1, -0.2, 1.0), v(0.8, 0.3, -0.5), a(-2.0, 1.5, 0.7);
    for (std::size_t f = 0; f < frames; ++f) {
        const double t = double(f) / rate_hz;
        take.at(f, 0) = p0 + v * t + 0.5 * a * t * t;
    }
    return take;
}

void cut(MarkerTake& take, std::size_t marker, std::size_t first, std::size_t count) {
    for (std::size_t f = first; f < first + count; ++f) take.set_missing(f, marker);
}

double max_error(const MarkerTake& a, const MarkerTake& truth, std::size_t marker, std::size_t first,
                 std::size_t count) {
    double e = 0.0;
    for (std::size_t f = first; f < first + count; ++f) e = std::max(e, (a.at(f, marker) - truth.at(f, marker)).norm());
    return e;
}

}  // namespace

TEST(GapRuns, FindsRunsAndEdges) {
    MarkerTake take({"A"}, 100.0, 10);
    for (int f : {2, 3, 6}) take.at(f, 0) = Eigen::Vector3d::Zero();
    const auto gaps = find_gaps(take, 0);
    ASSERT_EQ(gaps.size(), 3u);
    EXPECT_EQ(gaps[0].first, 0u);
    EXPECT_EQ(gaps[0].count, 2u);
    EXPECT_TRUE(gaps[0].at_start);
    EXPECT_EQ(gaps[1].first, 4u);
    EXPECT_EQ(gaps[1].count, 2u);
    EXPECT_TRUE(gaps[1].interior());
    EXPECT_EQ(gaps[2].first, 7u);
    EXPECT_EQ(gaps[2].count, 3u);
    EXPECT_TRUE(gaps[2].at_end);
    EXPECT_EQ(frames_for(0.25, 120.0), 30u);
}

TEST(MeasurementNoise, EstimatesTheNoiseNotTheMotion) {
    // 1 mm of white noise on human-like motion at 120 Hz: the third differences see the noise.
    EXPECT_NEAR(estimate_measurement_sigma(mimic::test::smooth_take(10, 120.0, 2000, 1e-3)), 1e-3, 0.05e-3);
    // Noise-free motion: the motion's own third differences stay far below a tenth of a millimetre.
    EXPECT_LT(estimate_measurement_sigma(mimic::test::smooth_take(10, 120.0, 2000)), 0.02e-3);
    EXPECT_EQ(estimate_measurement_sigma(MarkerTake({"A"}, 120.0, 3)), 0.0);
}

TEST(ConstantAccelerationModel, MatricesFollowTheWhiteJerkModel) {
    ConstantAccelerationOptions o;
    o.jerk_psd = 2.0;
    o.acceleration_psd = 0.0;  // the thesis model: white jerk only
    o.measurement_sigma_m = 0.002;
    const auto m = make_constant_acceleration_model(100.0, o);
    EXPECT_DOUBLE_EQ(m.A(0, 1), 0.01);
    EXPECT_DOUBLE_EQ(m.A(0, 2), 0.5e-4);
    EXPECT_DOUBLE_EQ(m.A(1, 2), 0.01);
    EXPECT_DOUBLE_EQ(m.A(2, 0), 0.0);
    EXPECT_NEAR(m.Q(0, 0), 2.0 * 1e-10 / 20.0, 1e-24);
    EXPECT_NEAR(m.Q(1, 2), 2.0 * 1e-4 / 2.0, 1e-18);
    EXPECT_NEAR(m.Q(2, 2), 2.0 * 0.01, 1e-15);
    EXPECT_DOUBLE_EQ(m.r, 4e-6);
    // White acceleration adds q_a [[T^3/3, T^2/2, 0], [T^2/2, T, 0], [0, 0, 0]].
    o.acceleration_psd = 3.0;
    const auto mixed = make_constant_acceleration_model(100.0, o);
    EXPECT_NEAR(mixed.Q(0, 0) - m.Q(0, 0), 3.0 * 1e-6 / 3.0, 1e-20);
    EXPECT_NEAR(mixed.Q(1, 1) - m.Q(1, 1), 3.0 * 0.01, 1e-15);
    EXPECT_DOUBLE_EQ(mixed.Q(2, 2), m.Q(2, 2));
    EXPECT_THROW(make_constant_acceleration_model(0.0, o), std::invalid_argument);
    o.jerk_psd = -1.0;
    EXPECT_THROW(make_constant_acceleration_model(100.0, o), std::invalid_argument);
}

TEST(KalmanGapFill, PredictsAParabolaThroughAGap) {
    const MarkerTake truth = parabola_take(300, 120.0);
    MarkerTake take = truth;
    cut(take, 0, 200, 24);  // 0.2 s after 200 frames of tracking
    KalmanGapFillOptions o;
    o.max_gap_s = 0.5;
    EXPECT_EQ(kalman_fill(take, o), 24u);
    // The model is exact for a parabola and the track has converged: the prediction misses by
    // less than 0.1 mm (the finite prior on v, a and the 1 mm measurement noise model leave a
    // small bias, not zero).
    EXPECT_LT(max_error(take, truth, 0, 200, 24), 1e-4);
    EXPECT_TRUE(take.filled(200, 0));
    EXPECT_FALSE(take.filled(199, 0));
    EXPECT_EQ(take.at(199, 0), truth.at(199, 0));  // measured samples pass through unchanged
}

TEST(KalmanGapFill, StreamingStepEqualsWholeTake) {
    MarkerTake truth = mimic::test::smooth_take(3, 120.0, 400, 0.5e-3);
    cut(truth, 0, 100, 20);
    cut(truth, 2, 250, 5);
    MarkerTake offline = truth;
    EXPECT_EQ(kalman_fill(offline), 12u + 5u);
    KalmanGapFiller filler(3, 120.0);
    std::vector<double> out(9);
    std::vector<std::uint8_t> predicted(3);
    for (std::size_t f = 0; f < truth.frame_count(); ++f) {
        filler.step({&truth.positions()[f * 9], 9}, out, predicted);
        for (std::size_t m = 0; m < 3; ++m) {
            EXPECT_EQ(predicted[m] != 0, offline.filled(f, m)) << "frame " << f << " marker " << m;
            for (int a = 0; a < 3; ++a) {
                const double expected = offline.at(f, m)[a];
                if (std::isnan(expected))
                    ASSERT_TRUE(std::isnan(out[m * 3 + a]));  // beyond max_gap (0.1 s = 12 frames)
                else
                    ASSERT_EQ(out[m * 3 + a], expected);
            }
        }
    }
    EXPECT_THROW(filler.step({truth.positions().data(), 6}, out, predicted), std::invalid_argument);
}

TEST(KalmanGapFill, StopsPredictingAfterMaxGapAndRestarts) {
    const MarkerTake truth = parabola_take(200, 100.0);
    MarkerTake take = truth;
    cut(take, 0, 50, 60);  // 0.6 s
    KalmanGapFillOptions o;
    o.max_gap_s = 0.2;  // 20 frames
    EXPECT_EQ(kalman_fill(take, o), 20u);
    EXPECT_TRUE(take.visible(69, 0));
    EXPECT_FALSE(take.visible(70, 0));
    EXPECT_FALSE(take.visible(109, 0));
    EXPECT_EQ(take.at(110, 0), truth.at(110, 0));
    // Never seen: nothing to predict from.
    MarkerTake empty({"A"}, 100.0, 10);
    EXPECT_EQ(kalman_fill(empty), 0u);
    EXPECT_FALSE(empty.visible(5, 0));
}

TEST(RtsGapFill, BridgesAParabolaExactly) {
    const MarkerTake truth = parabola_take(300, 120.0);
    MarkerTake take = truth;
    cut(take, 0, 100, 120);  // 1 s
    EXPECT_EQ(rts_fill(take), 120u);
    EXPECT_LT(max_error(take, truth, 0, 100, 120), 1e-5);
}

TEST(RtsGapFill, BeatsTheSplineOnNoisyHumanLikeMotion) {
    const MarkerTake truth = mimic::test::smooth_take(6, 120.0, 1200);
    const MarkerTake noisy = mimic::test::smooth_take(6, 120.0, 1200, 1e-3);
    for (std::size_t gap : {12u, 30u, 60u}) {
        const auto trials = plan_gap_trials(noisy, fully_visible_markers(noisy), gap, 8, 24, 42);
        // Score against the noise-free curve: cut, fill, compare with `truth`.
        auto score = [&](const MarkerFiller& fill) {
            double sum = 0.0;
            std::size_t n = 0;
            MarkerTake work = noisy;
            for (const auto& t : trials) {
                for (std::size_t f = t.first; f < t.first + t.count; ++f) work.set_missing(f, t.marker);
                fill(work, t.marker);
                for (std::size_t f = t.first; f < t.first + t.count; ++f) {
                    sum += (work.at(f, t.marker) - truth.at(f, t.marker)).squaredNorm();
                    ++n;
                    work.at(f, t.marker) = noisy.at(f, t.marker);
                    work.mark_filled(f, t.marker, false);
                }
            }
            return std::sqrt(sum / double(n));
        };
        const double rts = score([](MarkerTake& t, std::size_t m) { rts_fill_marker(t, m); });
        const double spline = score([](MarkerTake& t, std::size_t m) { cubic_spline_fill_marker(t, m); });
        const double linear = score([](MarkerTake& t, std::size_t m) { linear_fill_marker(t, m); });
        EXPECT_LT(rts, spline) << gap << " frames";
        EXPECT_LT(spline, linear) << gap << " frames";
        std::printf("gap %zu frames: rms rts %.2f mm, spline %.2f mm, linear %.2f mm\n", gap, rts * 1e3, spline * 1e3, linear * 1e3);
    }
}

TEST(RtsGapFill, EdgeGapsAreExtrapolatedBriefly) {
    const MarkerTake truth = parabola_take(200, 100.0);
    MarkerTake take = truth;
    cut(take, 0, 0, 30);
    cut(take, 0, 170, 30);
    RtsGapFillOptions o;
    o.max_edge_s = 0.1;  // 10 frames
    EXPECT_EQ(rts_fill(take, o), 20u);
    EXPECT_FALSE(take.visible(19, 0));
    EXPECT_TRUE(take.visible(20, 0));
    EXPECT_TRUE(take.visible(179, 0));
    EXPECT_FALSE(take.visible(180, 0));
    // Extrapolated from the smoothed edge state: within 0.5 mm over 0.1 s on a parabola.
    EXPECT_LT(max_error(take, truth, 0, 20, 10), 0.5e-3);
    EXPECT_LT(max_error(take, truth, 0, 170, 10), 0.5e-3);
}

TEST(RtsGapFill, LongInteriorGapsStayMissing) {
    const MarkerTake truth = parabola_take(400, 100.0);
    MarkerTake take = truth;
    cut(take, 0, 50, 150);  // 1.5 s > max_gap 1 s
    cut(take, 0, 300, 10);
    EXPECT_EQ(rts_fill(take), 10u);
    EXPECT_FALSE(take.visible(120, 0));
    EXPECT_TRUE(take.visible(305, 0));
    EXPECT_LT(max_error(take, truth, 0, 300, 10), 1e-5);
}

TEST(InterpolationGapFill, LinearAndSplineReproduceALine) {
    MarkerTake truth({"L"}, 100.0, 50);
    for (std::size_t f = 0; f < 50; ++f) truth.at(f, 0) = Eigen::Vector3d(0.01 * double(f), 1.0, -0.002 * double(f));
    for (auto fill : {&linear_fill, &cubic_spline_fill}) {
        MarkerTake take = truth;
        cut(take, 0, 10, 7);
        cut(take, 0, 30, 2);
        cut(take, 0, 45, 5);  // at the end: not filled
        EXPECT_EQ(fill(take, {}), 9u);
        EXPECT_LT(max_error(take, truth, 0, 10, 7), 1e-12);
        EXPECT_LT(max_error(take, truth, 0, 30, 2), 1e-12);
        EXPECT_FALSE(take.visible(47, 0));
    }
}

TEST(InterpolationGapFill, SplineFollowsASmoothCurve) {
    const MarkerTake truth = mimic::test::smooth_take(1, 120.0, 600);
    MarkerTake spline = truth, linear = truth;
    cut(spline, 0, 300, 12);
    cut(linear, 0, 300, 12);
    cubic_spline_fill(spline);
    linear_fill(linear);
    const double spline_error = max_error(spline, truth, 0, 300, 12);
    EXPECT_LT(spline_error, 2e-3);
    EXPECT_GT(max_error(linear, truth, 0, 300, 12), 3.0 * spline_error);
}

namespace {

// Four points of a body (not coplanar) and a rigid motion of it.
Eigen::Matrix3Xd four_points() {
    Eigen::Matrix3Xd from(3, 4);
    from << 0, 0.1, 0, 0.05, 0, 0, 0.12, 0.04, 0, 0, 0, 0.09;
    return from;
}

Eigen::Isometry3d some_motion() {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(0.5, -0.3, 1.2);
    return T;
}

}  // namespace

TEST(RigidFit, RecoversARotationAndTranslation) {
    const Eigen::Matrix3Xd from = four_points();
    const Eigen::Isometry3d T = some_motion();
    const RigidFit fit = fit_rigid(from, T * from);
    EXPECT_LT((fit.transform.matrix() - T.matrix()).norm(), 1e-12);
    EXPECT_LT(fit.rms_m, 1e-12);
    // A reflection is not a rotation: mirrored points give det(R) = +1 and a residual.
    Eigen::Matrix3Xd mirrored = from;
    mirrored.row(2) *= -1.0;
    const RigidFit mirror_fit = fit_rigid(from, mirrored);
    EXPECT_NEAR(mirror_fit.transform.linear().determinant(), 1.0, 1e-12);
    EXPECT_GT(mirror_fit.rms_m, 0.01);
}

TEST(RigidFit, WeightedFitFollowsTheHeavyPoints) {
    // Three points rigid, the fourth slid by 1 cm: unweighted, the slide tilts the whole fit; at
    // weight 1e-6 it only sets what the three leave free (nothing: they are not collinear).
    const Eigen::Matrix3Xd from = four_points();
    const Eigen::Isometry3d T = some_motion();
    Eigen::Matrix3Xd to = T * from;
    to.col(3) += Eigen::Vector3d(0.01, 0.0, 0.0);
    const Eigen::Vector4d weights(1.0, 1.0, 1.0, 1e-6);
    const RigidFit plain = fit_rigid(from, to), weighted = fit_rigid(from, to, weights);
    EXPECT_GT((plain.transform.matrix() - T.matrix()).norm(), 1e-3);
    EXPECT_LT((weighted.transform.matrix() - T.matrix()).norm(), 1e-6);
    // Equal weights are the plain fit; the residual stays the unweighted one.
    const RigidFit equal = fit_rigid(from, to, Eigen::Vector4d::Constant(3.0));
    EXPECT_LT((equal.transform.matrix() - plain.transform.matrix()).norm(), 1e-12);
    EXPECT_NEAR(weighted.rms_m, 0.005, 1e-4);  // the slid point's 1 cm over four points, RMS
}

namespace {

// Four markers on one rigid body tumbling through space, plus a marker on another body.
MarkerTake rigid_body_take(std::size_t frames, double rate_hz) {
    MarkerTake take({"A", "B", "C", "D", "E"}, rate_hz, frames);
    const Eigen::Vector3d local[4] = {{0.0, 0.0, 0.0}, {0.1, 0.0, 0.0}, {0.0, 0.12, 0.0}, {0.03, 0.04, 0.09}};
    for (std::size_t f = 0; f < frames; ++f) {
        const double t = double(f) / rate_hz;
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = (Eigen::AngleAxisd(1.5 * t, Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(0.4 * std::sin(3.0 * t), Eigen::Vector3d::UnitX()))
                         .toRotationMatrix();
        T.translation() = Eigen::Vector3d(0.5 * t, 0.2 * std::sin(2.0 * t), 1.0);
        for (std::size_t m = 0; m < 4; ++m) take.at(f, m) = T * local[m];
        take.at(f, 4) = mimic::test::smooth_motion(4, t);
    }
    return take;
}

}  // namespace

TEST(RigidSegmentFill, RebuildsAMarkerFromThreeMates) {
    const MarkerTake truth = rigid_body_take(400, 100.0);
    MarkerTake take = truth;
    cut(take, 3, 100, 150);  // 1.5 s: far beyond what a temporal fill can bridge
    cut(take, 0, 0, 20);     // at the start: rigid fill does not care
    RigidSegmentFillOptions per_frame;  // exact on a rigid body (the smoothed pose is not: see below)
    per_frame.pose_cutoff_hz = 0.0;
    const auto report = rigid_segment_fill(take, {{"A", "B", "C", "D"}, {"D", "E", "Nope"}}, per_frame);
    EXPECT_EQ(report.filled, 170u);
    ASSERT_EQ(report.unknown_markers.size(), 1u);
    EXPECT_EQ(report.unknown_markers[0], "Nope");
    EXPECT_LT(max_error(take, truth, 3, 100, 150), 1e-9);
    EXPECT_LT(max_error(take, truth, 0, 0, 20), 1e-9);
    EXPECT_TRUE(take.filled(120, 3));
}

TEST(RigidSegmentFill, NeedsThreeMeasuredMates) {
    const MarkerTake truth = rigid_body_take(200, 100.0);
    MarkerTake take = truth;
    cut(take, 3, 50, 50);
    cut(take, 2, 60, 10);  // frames 60-69: D and C lost, only A, B measured: rotation about AB unknown
    RigidSegmentFillOptions per_frame;
    per_frame.pose_cutoff_hz = 0.0;
    const auto report = rigid_segment_fill(take, {{"A", "B", "C", "D"}}, per_frame);
    EXPECT_EQ(report.filled, 40u);  // D in 50-59 and 70-99; C (mates A, B only) not at all
    EXPECT_FALSE(take.visible(65, 3));
    EXPECT_FALSE(take.visible(65, 2));
    EXPECT_TRUE(take.visible(55, 3));
    EXPECT_LT(max_error(take, truth, 3, 70, 30), 1e-9);
}

TEST(RigidSegmentFill, FilledSamplesAreNotMates) {
    const MarkerTake truth = rigid_body_take(200, 100.0);
    MarkerTake take = truth;
    cut(take, 3, 50, 50);
    for (std::size_t f = 60; f < 70; ++f) take.mark_filled(f, 2);  // C reconstructed earlier
    EXPECT_EQ(rigid_segment_fill(take, {{"A", "B", "C", "D"}}).filled, 40u);
    EXPECT_FALSE(take.visible(65, 3));
}

TEST(RigidSegmentFill, SkipsNonRigidReferences) {
    MarkerTake take = rigid_body_take(200, 100.0);
    // E moves independently of A and B: as mates of C they never fit within 2 mm.
    cut(take, 2, 80, 20);
    RigidSegmentFillOptions o;
    o.mates_from_any_marker = false;  // the groups alone: D would carry C
    o.max_distance_sd_m = 1.0;        // let E through the ranking: the fit residual must reject it
    o.max_fit_rms_m = 0.002;
    EXPECT_EQ(rigid_segment_fill(take, {{"A", "B", "E", "C"}}, o).filled, 0u);
    EXPECT_EQ(rigid_segment_fill(take, {{"A", "B", "D", "C"}}, o).filled, 20u);
}

TEST(SegmentRigidity, ExactOnARigidBodyAndFindsTheSlidingMarker) {
    MarkerTake take = rigid_body_take(400, 100.0);
    const auto groups = resolve_segment_groups(take, {{"A", "B", "C", "D"}, {"D", "E"}});
    auto rigid = segment_rigidity(take, groups);
    ASSERT_EQ(rigid.size(), 1u);  // the two-marker group is left out
    EXPECT_EQ(rigid[0].frames, 400u);
    for (const auto& m : rigid[0].markers) {
        EXPECT_LT(m.rms_m, 1e-9);
        EXPECT_LT(m.frame_to_frame_m, 1e-9);
        EXPECT_LT(m.leave_one_out_m, 1e-9);
    }
    // D slides 4 mm along the body's x axis, slowly (0.5 Hz): placed by the other three, it misses
    // by the slide itself, 4 mm / sqrt(2) RMS over whole periods; its frame-to-frame part is tiny.
    for (std::size_t f = 0; f < take.frame_count(); ++f) {
        const double t = double(f) / take.rate_hz();
        const Eigen::Vector3d body_x = (take.at(f, 1) - take.at(f, 0)).normalized();
        take.at(f, 3) += 0.004 * std::sin(std::numbers::pi * t) * body_x;
    }
    take.set_missing(10, 1);  // a frame without B is left out of the group's frames
    rigid = segment_rigidity(take, groups);
    ASSERT_EQ(rigid.size(), 1u);
    EXPECT_EQ(rigid[0].frames, 399u);
    const auto& d = rigid[0].markers[3];
    EXPECT_EQ(d.marker, 3u);
    EXPECT_NEAR(d.leave_one_out_m, 0.004 / std::sqrt(2.0), 0.05e-3);
    EXPECT_LT(d.frame_to_frame_m, 0.1e-3);
    for (std::size_t j = 0; j < 3; ++j) EXPECT_LT(rigid[0].markers[j].rms_m, d.rms_m);
}

// How rigid the CMU segments are, and how far a rigid body of one fixed shape (the best over the
// take) misses each marker: the context of the 2 mm target (docs/capture-cleaning.md, "Where the
// 2 mm target stands").
TEST(SegmentRigidity, CmuSegmentsAreNotRigidBodies) {
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file("mocap/cmu_02_05.c3d"));
    const MarkerTake take = read_c3d(path);
    const auto groups = resolve_segment_groups(take, mimic::test::cmu41_segment_groups());
    const auto rigid = segment_rigidity(take, groups);
    ASSERT_EQ(rigid.size(), 7u);  // head, thorax, pelvis, both forearms, both feet
    double sum_sq = 0.0;
    std::size_t count = 0;
    for (const auto& segment : rigid)
        for (const auto& m : segment.markers) {
            sum_sq += m.leave_one_out_m * m.leave_one_out_m * double(segment.frames);
            count += segment.frames;
            EXPECT_GT(m.rms_m, 0.9e-3) << take.names()[m.marker];  // 0.91 (RFHD) to 7.89 mm (RBAC)
            EXPECT_GT(m.leave_one_out_m, 3e-3) << take.names()[m.marker];  // 3.33 (LBHD) to 52 mm (LWRA)
            EXPECT_LT(m.frame_to_frame_m, 1e-3) << take.names()[m.marker];  // 0.18-0.85 mm
        }
    EXPECT_GT(std::sqrt(sum_sq / double(count)), 12e-3);  // 14.16 mm, against the fill's 2.47 mm at 1 s
}

TEST(SegmentMates, RanksEveryMateSetByItsRehearsal) {
    // D's rigid mates are A, B, C; E moves on its own. Sets of 3..4 from {A, B, C, E}: five.
    const MarkerTake take = rigid_body_take(300, 100.0);
    const auto sets = rank_mate_sets_by_prediction(take, 3, {0, 1, 2, 4}, 100, 150, 50, 3, 4);
    ASSERT_EQ(sets.size(), 5u);
    EXPECT_EQ(sets.front().mates, (std::vector<std::size_t>{0, 1, 2}));
    EXPECT_LT(sets.front().prediction_rms_m, 1e-9);  // rigid: the rehearsal is exact
    for (std::size_t i = 1; i < sets.size(); ++i) {
        EXPECT_LE(sets[i - 1].prediction_rms_m, sets[i].prediction_rms_m);
        EXPECT_GT(sets[i].prediction_rms_m, 1e-3);  // every other set holds E
    }
    EXPECT_EQ(choose_mates_by_prediction(take, 3, {0, 1, 2, 4}, 100, 150, 50, 3, 4).mates, sets.front().mates);
}

// Six markers on one rigid body, 400 frames at 100 Hz: it spins about z at `spin` rad/s, wobbles
// about `wobble_axis` by wobble sin(wobble_rate t) and drifts along x and y.
static MarkerTake tumbling_body(double spin, const Eigen::Vector3d& wobble_axis, double wobble, double wobble_rate,
                         double drift_x, double sway_y, double sway_rate) {
    const std::size_t frames = 400;
    MarkerTake truth({"A", "B", "C", "D", "E", "F"}, 100.0, frames);
    const Eigen::Vector3d local[6] = {{0.0, 0.0, 0.0},  {0.1, 0.0, 0.0},    {0.0, 0.12, 0.0},
                                      {0.03, 0.04, 0.09}, {-0.05, 0.02, 0.04}, {0.06, -0.03, -0.05}};
    for (std::size_t f = 0; f < frames; ++f) {
        const double t = double(f) / 100.0;
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = (Eigen::AngleAxisd(spin * t, Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(wobble * std::sin(wobble_rate * t), wobble_axis))
                         .toRotationMatrix();
        T.translation() = Eigen::Vector3d(drift_x * t, sway_y * std::sin(sway_rate * t), 1.0);
        for (std::size_t m = 0; m < 6; ++m) truth.at(f, m) = T * local[m];
    }
    return truth;
}

TEST(RigidSegmentFill, AveragedMateSetsStayExactOnARigidBody) {
    // Six markers on one tumbling body: the lost one has five mates, so the 4 best-rehearsed sets
    // of 3-4 all carry it exactly, and so does their weighted average.
    const MarkerTake truth = tumbling_body(1.5, Eigen::Vector3d::UnitX(), 0.4, 3.0, 0.5, 0.2, 2.0);
    MarkerTake take = truth;
    cut(take, 3, 100, 150);
    RigidSegmentFillOptions o;
    o.mate_sets = 4;
    o.pose_cutoff_hz = 0.0;
    EXPECT_EQ(rigid_segment_fill(take, {{"A", "B", "C", "D", "E", "F"}}, o).filled, 150u);
    EXPECT_LT(max_error(take, truth, 3, 100, 150), 1e-9);
}

TEST(RigidSegmentFill, FastPresetIsExactOnARigidBodyAndThreadsChangeNothing) {
    // The same tumbling body, three markers lost at overlapping times: in the fast preset the
    // raw-pose member (sharing the first set's setting) validates at the floor (10 um) and carries
    // the fill; the mate sets on the 8 Hz low-passed pose keep a small weight, so the fill is within
    // a few micrometres (1.6 um measured). Filled on one thread or several, every sample is the
    // same bit for bit.
    const MarkerTake truth = tumbling_body(1.2, Eigen::Vector3d::UnitY(), 0.5, 2.0, 0.4, 0.1, 3.0);
    MarkerTake gaps = truth;
    cut(gaps, 1, 60, 100);
    cut(gaps, 3, 120, 150);
    cut(gaps, 5, 200, 40);
    const SegmentGroups groups{{"A", "B", "C", "D", "E", "F"}};
    const RigidSegmentFillOptions fast = rigid_fill_options(FillQuality::fast);
    EXPECT_NE(fast, rigid_fill_options(FillQuality::accurate));
    EXPECT_STREQ(fill_quality_name(fast), "fast");
    EXPECT_STREQ(fill_quality_name(rigid_fill_options(FillQuality::accurate)), "accurate");
    MarkerTake one = gaps, several = gaps;
    EXPECT_EQ(rigid_segment_fill(one, groups, fast, 1).filled, 290u);
    EXPECT_EQ(rigid_segment_fill(several, groups, fast, 3).filled, 290u);
    EXPECT_LT(max_error(one, truth, 1, 60, 100), 5e-6);
    EXPECT_LT(max_error(one, truth, 3, 120, 150), 5e-6);
    EXPECT_LT(max_error(one, truth, 5, 200, 40), 5e-6);
    for (std::size_t f = 0; f < truth.frame_count(); ++f)
        for (std::size_t m = 0; m < 6; ++m) {
            ASSERT_EQ(Eigen::Vector3d(one.at(f, m)), Eigen::Vector3d(several.at(f, m))) << f << " " << m;
            ASSERT_EQ(one.filled(f, m), several.filled(f, m)) << f << " " << m;
        }
}

TEST(GapFillEvaluation, StudyGapsAreCutOnlyFromMeasuredSamples) {
    // Marker 0 carries the writer's own fill over frames 100-199 (a C3D residual of 0, read as
    // `filled`) and marker 1 is filled over all but 20 frames: the truth there is an interpolation,
    // so no study gap may remove it. Gaps of 30 frames, 12 frames of margin.
    MarkerTake take = mimic::test::smooth_take(3, 120.0, 300);
    for (std::size_t f = 100; f < 200; ++f) take.mark_filled(f, 0);
    for (std::size_t f = 20; f < 300; ++f) take.mark_filled(f, 1);
    const auto trials = plan_gap_trials(take, {0, 1, 2}, 30, 50, 12, 7);
    std::size_t per_marker[3] = {0, 0, 0}, before = 0, after = 0;
    for (const auto& t : trials) {
        ++per_marker[t.marker];
        for (std::size_t f = t.first; f < t.first + t.count; ++f) ASSERT_FALSE(take.filled(f, t.marker)) << f;
        if (t.marker == 0) (t.first + t.count <= 100 ? before : after) += 1;
    }
    EXPECT_EQ(per_marker[0], 50u);
    EXPECT_GT(before, 5u);  // both measured stretches are drawn from
    EXPECT_GT(after, 5u);
    EXPECT_EQ(per_marker[1], 0u);  // frames 12-19 leave no 30-frame stretch: given up, not looped on
    EXPECT_EQ(per_marker[2], 50u);
    // A take without fills draws exactly as before: the same stream, no redraw.
    const MarkerTake clean = mimic::test::smooth_take(3, 120.0, 300);
    const auto plain = plan_gap_trials(clean, {2}, 30, 50, 12, 7);
    std::mt19937_64 rng(7);
    for (std::size_t k = 0; k < plain.size(); ++k) EXPECT_EQ(plain[k].first, 12 + std::size_t(rng() % (300 - 30 - 24 + 1)));
}

namespace {

// Six markers on one tumbling body (as above) over 1200 frames at 120 Hz; the lost marker D sits
// 0.3 m from the others (a long lever arm); the others carry white noise of `sigma_m` per axis.
MarkerTake noisy_rigid_body_take(double sigma_m, MarkerTake* truth) {
    const std::size_t frames = 1200;
    MarkerTake take({"A", "B", "C", "D", "E", "F"}, 120.0, frames);
    const Eigen::Vector3d local[6] = {{0.0, 0.0, 0.0},  {0.1, 0.0, 0.0},   {0.0, 0.12, 0.0},
                                      {0.05, 0.05, 0.3}, {-0.05, 0.02, 0.04}, {0.06, -0.03, -0.05}};
    std::mt19937_64 rng(11);
    std::normal_distribution<double> noise(0.0, sigma_m);
    for (std::size_t f = 0; f < frames; ++f) {
        const double t = double(f) / 120.0;
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = (Eigen::AngleAxisd(1.5 * t, Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(0.4 * std::sin(3.0 * t), Eigen::Vector3d::UnitX()))
                         .toRotationMatrix();
        T.translation() = Eigen::Vector3d(0.5 * t, 0.2 * std::sin(2.0 * t), 1.0);
        for (std::size_t m = 0; m < 6; ++m) {
            truth->at(f, m) = T * local[m];
            take.at(f, m) = truth->at(f, m);
            if (m != 3) take.at(f, m) += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        }
    }
    return take;
}

double rms_error(const MarkerTake& a, const MarkerTake& truth, std::size_t marker, std::size_t first, std::size_t count) {
    double se = 0.0;
    for (std::size_t f = first; f < first + count; ++f) se += (a.at(f, marker) - truth.at(f, marker)).squaredNorm();
    return std::sqrt(se / double(count));
}

}  // namespace

TEST(RigidSegmentFill, SmoothedPoseKeepsTheMatesJitterOutOfTheFill) {
    // The per-frame fit of noisy mates tilts the frame by noise / (mate spread) every frame, and
    // the 0.3 m lever arm carries that into the fill; the pose fitted to the mates' low-passed
    // tracks (pose_cutoff_hz, 8 Hz by default) does not.
    MarkerTake truth({"A", "B", "C", "D", "E", "F"}, 120.0, 1200);
    const MarkerTake noisy = noisy_rigid_body_take(0.5e-3, &truth);
    const SegmentGroups groups = {{"A", "B", "C", "D", "E", "F"}};
    RigidSegmentFillOptions per_frame;
    per_frame.pose_cutoff_hz = 0.0;
    MarkerTake raw_fill = noisy, smooth_fill = noisy;
    cut(raw_fill, 3, 500, 120);
    cut(smooth_fill, 3, 500, 120);
    EXPECT_EQ(rigid_segment_fill(raw_fill, groups, per_frame).filled, 120u);
    EXPECT_EQ(rigid_segment_fill(smooth_fill, groups).filled, 120u);
    const double raw = rms_error(raw_fill, truth, 3, 500, 120), smooth = rms_error(smooth_fill, truth, 3, 500, 120);
    std::printf("1 s gap, 0.5 mm mate noise: per-frame pose %.3f mm, smoothed pose %.3f mm\n", raw * 1e3, smooth * 1e3);
    EXPECT_GT(raw, 1.0e-3);          // 1.86 mm
    EXPECT_LT(smooth, 0.6 * raw);    // 0.62 mm
    // Without noise the smoothed pose costs next to nothing (the fill of a rigid body is exact
    // with the per-frame fit, RebuildsAMarkerFromThreeMates).
    MarkerTake clean = truth;
    cut(clean, 3, 500, 120);
    EXPECT_EQ(rigid_segment_fill(clean, groups).filled, 120u);
    std::printf("noise-free: smoothed pose max error %.2e m\n", max_error(clean, truth, 3, 500, 120));
    EXPECT_LT(max_error(clean, truth, 3, 500, 120), 0.01e-3);
}

// ---- Real takes: the study of issue 3 (the table in docs/capture-cleaning.md) ----

namespace {

std::vector<mimic::test::GapFillStudyRow> study(const std::string& path, const SegmentGroups& groups,
                                                std::size_t* visible_markers) {
    const MarkerTake take = read_c3d(path);
    *visible_markers = fully_visible_markers(take).size();
    return mimic::test::run_gap_fill_study(take, groups);
}

double rms(const std::vector<mimic::test::GapFillStudyRow>& rows, double gap_s, const char* method) {
    const auto* row = mimic::test::find_row(rows, gap_s, method);
    EXPECT_NE(row, nullptr) << method << " at " << gap_s << " s";
    return row ? row->score.rms_m : 0.0;
}

// Targets shared by both takes: RTS below the cubic spline at every length (its measurement sigma
// taken from each track's noise: 0.85-0.96x the spline's error), both far below linear; the online
// Kalman filter, predicting from one side only, is the worst but fills every sample.
void expect_temporal_targets(const std::vector<mimic::test::GapFillStudyRow>& rows) {
    for (double gap_s : mimic::test::kStudyGapsS) {
        const double rts = rms(rows, gap_s, "rts"), spline = rms(rows, gap_s, "spline");
        EXPECT_LT(rts, spline) << gap_s << " s";
        EXPECT_LT(spline, rms(rows, gap_s, "linear")) << gap_s << " s";
        EXPECT_GT(rms(rows, gap_s, "kalman"), rts) << gap_s << " s";
        EXPECT_EQ(mimic::test::find_row(rows, gap_s, "kalman")->score.unfilled, 0u);
        EXPECT_EQ(mimic::test::find_row(rows, gap_s, "rts")->score.unfilled, 0u);
        // The pipeline's cleaning is the segment wherever three mates are measured, the smoother on
        // the rest: under 0.8 x the smoother's error at 0.1 s (0.33-0.76 x measured), under 0.6 x
        // from 0.25 s (0.03-0.41 x).
        const double pipeline = rms(rows, gap_s, "pipeline");
        EXPECT_LT(pipeline, (gap_s < 0.2 ? 0.8 : 0.6) * rts) << gap_s << " s";
        EXPECT_EQ(mimic::test::find_row(rows, gap_s, "pipeline")->score.unfilled, 0u);
    }
}

// The fill target revised in issue 15, for both presets: rigid fill at most 2 mm RMS up to 0.25 s
// gaps and 2.5 mm at 1 s. And the fast preset's accuracy cost: within 0.12 mm of the accurate one
// at every length (-0.01 to 0.10 mm measured on both takes).
void expect_revised_fill_target(const std::vector<mimic::test::GapFillStudyRow>& rows) {
    for (const char* method : {"rigid", "rigid-accurate"}) {
        EXPECT_LE(rms(rows, 0.1, method), 2.0e-3) << method;
        EXPECT_LE(rms(rows, 0.25, method), 2.0e-3) << method;
        EXPECT_LE(rms(rows, 1.0, method), 2.5e-3) << method;
    }
    for (double gap_s : mimic::test::kStudyGapsS)
        EXPECT_LT(rms(rows, gap_s, "rigid"), rms(rows, gap_s, "rigid-accurate") + 0.12e-3) << gap_s << " s";
}

}  // namespace

TEST(GapFillStudy, CmuWalk) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "the study takes over 10 min under ASan/UBSan: its values are asserted in the optimized "
                    "build, GapFillStudy.OneLongGapPerMarker runs the same fill on the real take here";
#endif
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file("mocap/cmu_02_05.c3d"));
    std::size_t visible = 0;
    const auto rows = study(path, mimic::test::cmu41_segment_groups(), &visible);
    mimic::test::print_gap_fill_study("cmu_02_05.c3d", rows);
    EXPECT_EQ(visible, 40u);  // one of the 41 markers has gaps of its own
    const double sigma = estimate_measurement_sigma(read_c3d(path));
    EXPECT_GT(sigma, 0.05e-3);  // 0.09 mm
    EXPECT_LT(sigma, 0.2e-3);
    EXPECT_EQ(mimic::test::find_row(rows, 0.1, "rts")->score.trials, 200u);
    EXPECT_EQ(mimic::test::find_row(rows, 0.1, "rigid")->score.trials, 145u);  // 3 mates visible
    expect_temporal_targets(rows);
    // Rigid fill (mates chosen per gap from the data, the pose fitted to their 8 Hz low-passed
    // tracks, the local track bridged by regression on the neighbours with cross-validated edge
    // slopes and relaxing edge offsets, the mates weighted by their distance spread, averaged over
    // the 4 best-rehearsed mate sets, the raw-pose member and the centroid-frame member). The
    // default, FillQuality::fast (later members reuse the first set's setting): 1.21 / 1.95 / 2.22
    // / 2.49 mm at 0.1 / 0.25 / 0.5 / 1 s; accurate (each member searches its own): 1.20 / 1.96 /
    // 2.19 / 2.47; the best set alone: 1.23 / 2.06 / 2.36 / 2.84. The revised target (2 mm up to
    // 0.25 s, 2.5 mm at 1 s) holds for both, fast's 1 s with 0.01 mm to spare. The gaps are cut
    // from measured samples only: the 550 samples the CMU lab filled itself (C3D residual 0) are no
    // truth. The straight local bridge is beaten from 0.25 s on (2.58 / 3.76 / 6.25 mm), the
    // smoother on the same gaps at every length, by 37x at 1 s (91.2 mm).
    EXPECT_LT(rms(rows, 0.1, "rigid"), 1.3e-3);
    EXPECT_LT(rms(rows, 0.5, "rigid"), 2.3e-3);
    expect_revised_fill_target(rows);
    for (double gap_s : mimic::test::kStudyGapsS)
        EXPECT_LT(rms(rows, gap_s, "rigid-accurate"), rms(rows, gap_s, "rigid-one-set")) << gap_s << " s";
    for (double gap_s : {0.25, 0.5, 1.0})
        EXPECT_LT(rms(rows, gap_s, "rigid"), rms(rows, gap_s, "rigid-one-set")) << gap_s << " s";
    for (double gap_s : {0.25, 0.5, 1.0}) EXPECT_LT(rms(rows, gap_s, "rigid"), 0.9 * rms(rows, gap_s, "rigid-linear"));
    EXPECT_LT(rms(rows, 1.0, "rigid"), 0.7 * rms(rows, 1.0, "rigid-linear"));
    for (double gap_s : mimic::test::kStudyGapsS) EXPECT_LT(rms(rows, gap_s, "rigid"), rms(rows, gap_s, "rts@rigid"));
    EXPECT_LT(rms(rows, 1.0, "rigid"), 0.05 * rms(rows, 1.0, "rts@rigid"));
    EXPECT_EQ(mimic::test::find_row(rows, 1.0, "rigid")->score.unfilled, 0u);
}

TEST(GapFillStudy, PlugInGaitMovement) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "the study takes over 10 min under ASan/UBSan: its values are asserted in the optimized "
                    "build, GapFillStudy.OneLongGapPerMarker runs the same fill on the real take here";
#endif
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file("mocap/pig_movement_trial.c3d"));
    std::size_t visible = 0;
    const auto rows = study(path, mimic::test::plug_in_gait_segment_groups(), &visible);
    mimic::test::print_gap_fill_study("pig_movement_trial.c3d", rows);
    EXPECT_EQ(visible, 39u);
    EXPECT_EQ(mimic::test::find_row(rows, 0.1, "rts")->score.trials, 195u);
    EXPECT_EQ(mimic::test::find_row(rows, 0.1, "rigid")->score.trials, 105u);
    expect_temporal_targets(rows);
    // Rigid fill, fast (the default): 0.03 / 0.63 / 1.59 / 2.23 mm at 0.1 / 0.25 / 0.5 / 1 s;
    // accurate: 0.03 / 0.62 / 1.52 / 2.13 (the best-rehearsed mate set alone: 0.05 / 0.67 / 1.74 /
    // 2.35; the straight local bridge: 0.44 / 2.25 / 3.41 / 3.96 mm), where RTS is off by 5 cm on
    // the same gaps at 1 s. At 1 s the left wrist and the iliac spines, learnt from a 2.7 s take,
    // miss by 4-6 mm.
    EXPECT_LT(rms(rows, 0.1, "rigid"), 0.1e-3);
    EXPECT_LT(rms(rows, 0.25, "rigid"), 0.75e-3);
    EXPECT_LT(rms(rows, 0.5, "rigid"), 1.7e-3);
    EXPECT_LT(rms(rows, 1.0, "rigid"), 2.3e-3);
    expect_revised_fill_target(rows);
    for (double gap_s : {0.25, 0.5, 1.0}) {
        EXPECT_LT(rms(rows, gap_s, "rigid"), rms(rows, gap_s, "rigid-one-set")) << gap_s << " s";
        EXPECT_LT(rms(rows, gap_s, "rigid-accurate"), rms(rows, gap_s, "rigid-one-set")) << gap_s << " s";
    }
    for (double gap_s : mimic::test::kStudyGapsS)
        EXPECT_LT(rms(rows, gap_s, "rigid"), 0.7 * rms(rows, gap_s, "rigid-linear")) << gap_s << " s";
    for (double gap_s : mimic::test::kStudyGapsS) EXPECT_LT(rms(rows, gap_s, "rigid"), rms(rows, gap_s, "rts@rigid"));
    EXPECT_EQ(mimic::test::find_row(rows, 1.0, "rigid")->score.unfilled, 0u);
}

// The study's rigid fill on a fifth of its 1 s CMU gaps (one per marker), cheap enough for every
// build, the sanitizer ones included.
TEST(GapFillStudy, OneLongGapPerMarker) {
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file("mocap/cmu_02_05.c3d"));
    const MarkerTake take = read_c3d(path);
    const auto resolved = resolve_segment_groups(take, mimic::test::cmu41_segment_groups());
    std::vector<GapTrial> with_mates;
    for (const auto& t : plan_gap_trials(take, fully_visible_markers(take), 120, 1, 12, 77))
        if (mates_visible_throughout(take, t, resolved, 3)) with_mates.push_back(t);
    const RigidSegmentFillOptions pipeline = hn::CleaningOptions{}.rigid;  // the default, FillQuality::fast
    const GapFillScore score = score_gap_fill(
        take, with_mates, [&](MarkerTake& t, std::size_t m) { rigid_segment_fill_marker(t, m, resolved, pipeline); });
    std::printf("one 1 s gap per marker: %zu gaps, rigid %.2f mm RMS, max %.1f mm\n", score.trials,
                score.rms_m * 1e3, score.max_m * 1e3);
    EXPECT_EQ(score.trials, 29u);  // of 40 fully visible markers, 29 keep three profile mates
    EXPECT_EQ(score.unfilled, 0u);
    EXPECT_LT(score.rms_m, 2.5e-3);  // 2.26 mm, the default (fast; the study: 2.49 mm on its 145 1 s gaps)
}

TEST(GapFillRobustness, RandomMissingPatternsNeverCorruptMeasuredSamples) {
    // Random gap patterns (single frames to whole tracks, at the edges too) through every filler
    // and the filters: measured samples stay bit-identical, every sample is either finite or
    // missing in all three coordinates, filled flags only on previously missing samples.
    std::mt19937_64 rng(11);
    for (int round = 0; round < 20; ++round) {
        MarkerTake take = mimic::test::smooth_take(6, 120.0, 300, 1e-3, std::uint64_t(round));
        for (std::size_t m = 0; m < 6; ++m) {
            const std::size_t gaps = rng() % 6;
            for (std::size_t g = 0; g < gaps; ++g) {
                const std::size_t first = rng() % 300, count = 1 + rng() % (round % 4 == 0 ? 300 : 40);
                cut(take, m, first, std::min<std::size_t>(count, 300 - first));
            }
        }
        const MarkerTake before = take;
        std::vector<MarkerTake> results(5, take);
        kalman_fill(results[0]);
        rts_fill(results[1]);
        linear_fill(results[2]);
        cubic_spline_fill(results[3]);
        rigid_segment_fill(results[4], {{"M0", "M1", "M2", "M3"}, {"M3", "M4", "M5"}});
        for (const MarkerTake& r : results)
            for (std::size_t f = 0; f < 300; ++f)
                for (std::size_t m = 0; m < 6; ++m) {
                    const Eigen::Vector3d p = r.at(f, m);
                    ASSERT_TRUE(p.allFinite() || p.array().isNaN().all()) << round << " " << f << " " << m;
                    if (before.visible(f, m)) {
                        ASSERT_EQ(p, before.at(f, m));
                        ASSERT_FALSE(r.filled(f, m));
                    } else {
                        ASSERT_EQ(r.filled(f, m), r.visible(f, m));
                    }
                }
    }
}
