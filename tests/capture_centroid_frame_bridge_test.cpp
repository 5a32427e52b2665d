// The centroid-frame bridge (src/capture/centroid_frame_bridge.*) and its place in the rigid
// fill's average over mate sets (rigid_segment_fill.cpp, RigidSegmentFillOptions::
// centroid_frame_member): a marker that moves with its mates' centre but not with their rotation.
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "src/capture/centroid_frame_bridge.hpp"
#include "src/capture/rigid_segment_fill.hpp"

using namespace mimic;
using namespace mimic::capture;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRate = 120.0;
constexpr std::size_t kFrames = 720;               // 6 s
constexpr std::size_t kGapFirst = 300, kGapEnd = 420;  // 1 s
enum : std::size_t { kMarker, kA, kB, kC, kNeighbour };

// 6 s of a walk: the segment's centre c(t) goes forward at 0.8 m/s with a sideways sway and a
// vertical bob. Three mates sit 3 cm around c on a loose cluster plate that wobbles about two axes
// (0.5 rad about z at 0.7 Hz, 0.4 rad about x at 0.43 Hz); the marker rides the segment at a fixed
// offset from c and does not turn with the plate; a neighbour 27 cm away slides slowly on its own.
// So the marker's track in the mates' frame turns with the plate (and the one neighbour cannot
// tell the regression the plate's full rotation), while relative to the mates' centroid it is still.
MarkerTake wobbling_plate() {
    MarkerTake take({"M", "A", "B", "C", "N"}, kRate, kFrames);
    const Eigen::Vector3d plate[3] = {{0.03, 0.0, 0.005}, {-0.015, 0.026, -0.0025}, {-0.015, -0.026, -0.0025}};
    for (std::size_t f = 0; f < kFrames; ++f) {
        const double t = double(f) / kRate, tau = 2.0 * std::numbers::pi;
        const Eigen::Vector3d c(0.8 * t, 0.1 * std::sin(tau * 0.5 * t), 1.0 + 0.02 * std::sin(tau * 1.1 * t));
        const Eigen::Matrix3d r = (Eigen::AngleAxisd(0.5 * std::sin(tau * 0.7 * t), Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(0.4 * std::sin(tau * 0.43 * t + 1.0), Eigen::Vector3d::UnitX()))
                                      .toRotationMatrix();
        take.at(f, kMarker) = c + Eigen::Vector3d(0.08, 0.03, -0.05);
        for (std::size_t i = 0; i < 3; ++i) take.at(f, kA + i) = c + r * plate[i];
        take.at(f, kNeighbour) = c + Eigen::Vector3d(0.25, -0.1, 0.05 + 0.01 * std::sin(tau * 0.3 * t));
    }
    return take;
}

double gap_rms(const MarkerTake& filled, const MarkerTake& truth, std::size_t marker) {
    double sum = 0.0;
    for (std::size_t f = kGapFirst; f < kGapEnd; ++f)
        sum += (filled.at(f, marker) - truth.at(f, marker)).squaredNorm();
    return std::sqrt(sum / double(kGapEnd - kGapFirst));
}

MarkerTake with_gap(const MarkerTake& take) {
    MarkerTake cut = take;
    for (std::size_t f = kGapFirst; f < kGapEnd; ++f) cut.at(f, kMarker) = Eigen::Vector3d::Constant(kNaN);
    return cut;
}

}  // namespace

TEST(CentroidFrameBridge, FollowsAMarkerStillRelativeToTheMatesCentre) {
    const MarkerTake truth = wobbling_plate();
    MarkerTake cut = with_gap(truth);
    // A mate lost for 5 frames inside the gap: no centroid there, those frames stay unbridged.
    for (std::size_t f = 350; f < 355; ++f) cut.at(f, kB) = Eigen::Vector3d::Constant(kNaN);
    const CentroidFrameBridge b =
        bridge_in_centroid_frame(cut, kMarker, {kA, kB, kC}, {kA, kB, kC, kNeighbour}, kGapFirst, kGapEnd, 0, kFrames);
    ASSERT_EQ(b.lab.cols(), Eigen::Index(kGapEnd - kGapFirst));
    double sum = 0.0;
    std::size_t bridged = 0;
    for (std::size_t f = kGapFirst; f < kGapEnd; ++f) {
        const Eigen::Vector3d p = b.lab.col(Eigen::Index(f - kGapFirst));
        if (f >= 350 && f < 355) {
            EXPECT_FALSE(p.allFinite()) << f;
            continue;
        }
        ASSERT_TRUE(p.allFinite()) << f;
        sum += (p - truth.at(f, kMarker)).squaredNorm();
        ++bridged;
    }
    EXPECT_EQ(bridged, 115u);
    // The marker is a constant offset from the centroid: the bridge is exact to rounding, and so
    // is its cross-validation (which gives it its weight in the rigid fill's average).
    EXPECT_LT(std::sqrt(sum / double(bridged)), 1e-9);
    EXPECT_LT(b.validation_rms_m, 1e-9);
    // Without mates there is no frame: nothing is bridged.
    const CentroidFrameBridge none = bridge_in_centroid_frame(cut, kMarker, {}, {kNeighbour}, kGapFirst, kGapEnd, 0, kFrames);
    EXPECT_FALSE(none.lab.array().isFinite().any());
}

TEST(CentroidFrameBridge, CarriesTheRigidFillWhereTheMatesFrameTurnsWrong) {
    const MarkerTake truth = wobbling_plate();
    const ResolvedSegmentGroups groups{{{kMarker, kA, kB, kC}}, {0}, {}};
    RigidSegmentFillOptions with;
    with.mates_from_any_marker = false;  // the plate's three markers are the mates
    RigidSegmentFillOptions without = with;
    without.centroid_frame_member = false;
    MarkerTake a = with_gap(truth), b = with_gap(truth);
    EXPECT_EQ(rigid_segment_fill_marker(a, kMarker, groups, with), kGapEnd - kGapFirst);
    EXPECT_EQ(rigid_segment_fill_marker(b, kMarker, groups, without), kGapEnd - kGapFirst);
    const double rms_with = gap_rms(a, truth, kMarker), rms_without = gap_rms(b, truth, kMarker);
    std::printf("rigid fill over 1 s: %.3g mm with the centroid member, %.3f mm without\n", rms_with * 1e3,
                rms_without * 1e3);
    // The mates' frame bridge turns the marker with the plate; the one neighbour explains only part
    // of that turn (7.55 mm RMS). The centroid member's cross-validated error is near zero, so the
    // 1 / error^2 average follows it (its weight is capped by the 10 um floor: not exactly zero).
    EXPECT_GT(rms_without, 5e-3);
    EXPECT_LT(rms_with, 1e-6);
}
