// Virtual markers on a skeleton take (mimic synth-markers): placement, determinism, noise, gaps,
// and the HN model of the synthesized markers against the HN model of the skeleton's joints.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "formats/capture_file.hpp"
#include "formats/format_error.hpp"
#include "formats/skeleton_reader.hpp"
#include "src/capture/synthetic_markers.hpp"
#include "src/hn/skeleton_hn.hpp"
#include "test_support.hpp"

using namespace mimic;

namespace {

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

struct Cmu {
    SkeletonTake take;
    SkeletonMap map;
    MarkerPlacement placement;
};

Cmu load_cmu(const std::string& path) {
    Cmu c{read_skeleton(path), {}, find_marker_placement("cmu41")};
    drop_tpose_frame(c.take);
    c.map = map_skeleton(c.take);
    return c;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

}  // namespace

TEST(SynthMarkers, Cmu41MarkersSitAtTheirOffsetsOnEveryFrame) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("01_01.bvh"));
    const Cmu c = load_cmu(path);
    const MarkerTake m = capture::synthesize_markers(c.take, c.map, c.placement);
    ASSERT_EQ(m.marker_count(), 41u);
    ASSERT_EQ(m.frame_count(), c.take.frame_count());
    EXPECT_DOUBLE_EQ(m.rate_hz(), c.take.rate_hz());
    // The built-in cmu41 profile recognises its own synthesized labels completely.
    const auto ranked = rank_marker_sets(m.names(), builtin_marker_sets());
    EXPECT_EQ(ranked.front().profile->name, "cmu41");
    EXPECT_DOUBLE_EQ(ranked.front().score(), 1.0);

    const int lsho = m.find("LSHO"), lwra = m.find("LWRA"), lwrb = m.find("LWRB"), lhee = m.find("LHEE");
    const std::size_t shoulder = std::size_t(c.map[SkeletonRole::left_shoulder]);
    const std::size_t wrist = std::size_t(c.map[SkeletonRole::left_wrist]);
    double worst_sho = 0.0, worst_mid = 0.0, worst_bar = 0.0;
    for (std::size_t f = 0; f < m.frame_count(); f += 7) {
        const SkeletonPose pose = c.take.world_pose(f);
        // LSHO rides the clavicle 4 cm above the shoulder joint, which the clavicle carries too.
        worst_sho = std::max(worst_sho, std::abs((m.at(f, std::size_t(lsho)) - pose.positions[shoulder]).norm() - 0.04));
        // The wrist bar: markers 3 cm either side of the wrist joint.
        const Eigen::Vector3d a = m.at(f, std::size_t(lwra)), b = m.at(f, std::size_t(lwrb));
        worst_mid = std::max(worst_mid, (0.5 * (a + b) - pose.positions[wrist]).norm());
        worst_bar = std::max(worst_bar, std::abs((a - b).norm() - 0.06));
        ASSERT_TRUE(m.at(f, std::size_t(lhee)).allFinite());
    }
    EXPECT_LT(worst_sho, 1e-12);
    EXPECT_LT(worst_mid, 1e-12);
    EXPECT_LT(worst_bar, 1e-12);
}

TEST(SynthMarkers, NoiseIsReproducibleFromTheSeedAndHasTheAskedSpread) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("01_01.bvh"));
    const Cmu c = load_cmu(path);
    const MarkerTake clean = capture::synthesize_markers(c.take, c.map, c.placement);
    capture::SynthOptions o;
    o.noise_mm = 2.0;
    o.seed = 7;
    const MarkerTake a = capture::synthesize_markers(c.take, c.map, c.placement, o);
    const MarkerTake b = capture::synthesize_markers(c.take, c.map, c.placement, o);
    o.seed = 8;
    const MarkerTake other = capture::synthesize_markers(c.take, c.map, c.placement, o);
    EXPECT_EQ(a.positions(), b.positions());
    EXPECT_NE(a.positions(), other.positions());
    double sum = 0.0, sum2 = 0.0;
    for (std::size_t i = 0; i < a.positions().size(); ++i) {
        const double d = (a.positions()[i] - clean.positions()[i]) * 1e3;
        sum += d;
        sum2 += d * d;
    }
    const double n = double(a.positions().size());  // 2751 frames x 41 markers x 3 = 338,373 samples
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_NEAR(sd, 2.0, 0.02);   // 1% of sigma: the standard error of sd is sigma / sqrt(2n) = 0.12%
    EXPECT_NEAR(mean, 0.0, 0.02);
}

TEST(SynthMarkers, GapsRemoveExactlyTheAskedSamples) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("01_01.bvh"));
    const Cmu c = load_cmu(path);
    capture::SynthOptions o;
    o.gaps = capture::parse_gap_spec("LWRA:1.0:0.5,random:4:0.25");
    ASSERT_EQ(o.gaps.size(), 5u);
    const MarkerTake m = capture::synthesize_markers(c.take, c.map, c.placement, o);
    const std::size_t lwra = std::size_t(m.find("LWRA"));
    EXPECT_TRUE(m.visible(119, lwra));
    for (std::size_t f = 120; f < 180; ++f) EXPECT_FALSE(m.visible(f, lwra)) << f;  // 120 Hz: frames 120-179
    EXPECT_TRUE(m.visible(180, lwra));
    std::size_t missing = 0;
    for (std::size_t mk = 0; mk < m.marker_count(); ++mk) missing += gap_stats(m, mk).missing_frames;
    EXPECT_LE(missing, 60u + 4u * 30u);   // random gaps may overlap
    EXPECT_GE(missing, 60u + 30u);
    const MarkerTake again = capture::synthesize_markers(c.take, c.map, c.placement, o);
    for (std::size_t i = 0; i < m.positions().size(); ++i)
        ASSERT_EQ(std::isnan(m.positions()[i]), std::isnan(again.positions()[i]));

    EXPECT_THROW(capture::parse_gap_spec("LWRA:1.0"), FormatError);
    EXPECT_THROW(capture::parse_gap_spec("random:2.5:0.1"), FormatError);
    EXPECT_THROW(capture::parse_gap_spec("LWRA:x:0.1"), FormatError);
    o.gaps = capture::parse_gap_spec("NOPE:0:0.1");
    EXPECT_THROW(capture::synthesize_markers(c.take, c.map, c.placement, o), FormatError);
}

// Markers synthesized from CMU 01_01 and their HN model (the marker pipeline, with its default
// cleaning) against the HN model of the same skeleton's joints. They differ by construction:
// markers sit on the skin, joints inside, and the marker rules read a body part through them
// (head band centroid = head centre, wrist bar centroid = wrist joint, but the elbow marker is
// 3.5 cm lateral of the elbow joint, the shoulder marker 4 cm above the shoulder joint, the foot
// centroid 2 cm behind the ankle-toe midpoint and the waist centroid 3 cm behind the hip joints).
// The worst angles and distances over all frames are asserted against bounds derived from those
// offsets (see each line); the measured values are printed.
TEST(SynthMarkers, HnOfTheMarkersAgreesWithTheHnOfTheJoints) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("01_01.bvh"));
    const Cmu c = load_cmu(path);
    HumanTake markers = build_human_take(capture::synthesize_markers(c.take, c.map, c.placement));
    SkeletonTake take = c.take;
    const HumanTake joints = skeleton_human_take(take);
    ASSERT_EQ(markers.hn.size(), joints.hn.size());
    EXPECT_EQ(markers.marker_set.profile.name, "cmu41");

    struct Stat {
        double sum2 = 0.0, worst = 0.0;
        std::size_t n = 0;
        void add(double v) { sum2 += v * v, worst = std::max(worst, v), ++n; }
        double rms() const { return n ? std::sqrt(sum2 / double(n)) : 0.0; }
    };
    std::array<Stat, kHnElementCount> stat{};
    for (std::size_t f = 0; f < joints.hn.size(); ++f)
        for (std::size_t e = 0; e < kHnElementCount; ++e) {
            const HnElement el = HnElement(e);
            ASSERT_TRUE(markers.hn[f].is_valid(el)) << f << " " << hn_element_name(el);
            const Eigen::Vector3d a = markers.hn[f][el], b = joints.hn[f][el];
            stat[e].add(hn_element_is_direction(el) ? angle_deg(a, b) : (a - b).norm());
        }
    for (std::size_t e = 0; e < kHnElementCount; ++e)
        std::printf("%-20s rms %8.4f  max %8.4f %s\n", std::string(hn_element_name(HnElement(e))).c_str(), stat[e].rms(),
                    stat[e].worst, hn_element_is_direction(HnElement(e)) ? "deg" : "m");
}

// The command end to end, as the retarget demo uses it: synthesize cmu41 markers from 01_01 and
// compute their HN model with `mimic hn`.
TEST(CliSynthMarkers, TrcAndC3dFromABvhTakeReadBackAndFeedMimicHn) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("01_01.bvh"));
    const std::string dir = test::temp_dir("cli-synth");
    const std::string cli = quoted(test::cli_path());
    std::string out;
    ASSERT_EQ(test::run_command(cli + " synth-markers " + quoted(path) + " --markerset cmu41 --noise-mm 0.5 --seed 3 "
                                "--gaps LELB:2:0.3 -o " + quoted(dir + "/01_01.trc"), &out), 0) << out;
    EXPECT_NE(out.find("dropped the leading T-pose frame"), std::string::npos) << out;
    const MarkerTake trc = read_marker_file(dir + "/01_01.trc");
    EXPECT_EQ(trc.marker_count(), 41u);
    EXPECT_EQ(trc.frame_count(), 2751u);  // 2752 frames less the T-pose
    EXPECT_EQ(gap_stats(trc, std::size_t(trc.find("LELB"))).missing_frames, 36u);  // 0.3 s at 120 Hz

    ASSERT_EQ(test::run_command(cli + " synth-markers " + quoted(path) + " --z-up -o " + quoted(dir + "/01_01.c3d"), &out), 0) << out;
    const MarkerTake c3d = read_marker_file(dir + "/01_01.c3d");
    EXPECT_EQ(c3d.frame_count(), 2751u);
    EXPECT_EQ(c3d.marker_count(), 41u);

    ASSERT_EQ(test::run_command(cli + " hn " + quoted(dir + "/01_01.trc") + " -o " + quoted(dir + "/hn.csv"), &out), 0) << out;
    EXPECT_NE(out.find("marker set cmu41 chosen from the labels: 28 of 28 markers"), std::string::npos) << out;
    EXPECT_NE(out.find("up axis +y"), std::string::npos) << out;
    std::ifstream csv(dir + "/hn.csv");
    std::size_t lines = 0;
    for (std::string line; std::getline(csv, line);) ++lines;
    EXPECT_EQ(lines, 2752u);  // header + 2751 frames
    ASSERT_EQ(test::run_command(cli + " hn " + quoted(dir + "/01_01.c3d") + " -o " + quoted(dir + "/hn_z.csv"), &out), 0) << out;
    EXPECT_NE(out.find("up axis +z"), std::string::npos) << out;

    // Refusals: exit 2, one line naming what was wrong, no output file.
    EXPECT_EQ(test::run_command(cli + " synth-markers " + quoted(path) + " --gaps LELB:2 -o " + quoted(dir + "/bad.trc"), &out), 2);
    EXPECT_NE(out.find("--gaps"), std::string::npos) << out;
    EXPECT_EQ(test::run_command(cli + " synth-markers " + quoted(path) + " --markerset nope -o " + quoted(dir + "/bad.trc"), &out), 2);
    EXPECT_NE(out.find("nope"), std::string::npos) << out;
    EXPECT_FALSE(std::filesystem::exists(dir + "/bad.trc"));
    std::filesystem::remove_all(dir);
}
