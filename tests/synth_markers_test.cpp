// Virtual markers on a skeleton take (mimic synth-markers): placement, determinism, noise, gaps,
// and the HN model of the synthesized markers against the HN model of the skeleton's joints.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "formats/capture_file.hpp"
#include "formats/format_error.hpp"
#include "formats/skeleton_reader.hpp"
#include "src/hn/synthetic_markers.hpp"
#include "src/hn/skeleton_hn.hpp"
#include "test_support.hpp"

using namespace mimic;

namespace {

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

struct Cmu {
    SkeletonTake take;
    hn::SkeletonMap map;
    hn::MarkerPlacement placement;
};

Cmu load_cmu(const std::string& path) {
    Cmu c{read_skeleton(path), {}, hn::find_marker_placement("cmu41")};
    drop_tpose_frame(c.take);
    c.map = hn::map_skeleton(c.take);
    return c;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

}  // namespace

TEST(SynthMarkers, Cmu41MarkersSitAtTheirOffsetsOnEveryFrame) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("01_01.bvh"));
    const Cmu c = load_cmu(path);
    const MarkerTake m = hn::synthesize_markers(c.take, c.map, c.placement);
    ASSERT_EQ(m.marker_count(), 41u);
    ASSERT_EQ(m.frame_count(), c.take.frame_count());
    EXPECT_DOUBLE_EQ(m.rate_hz(), c.take.rate_hz());
    // The built-in cmu41 profile recognises its own synthesized labels completely.
    const auto ranked = hn::rank_marker_sets(m.names(), hn::builtin_marker_sets());
    EXPECT_EQ(ranked.front().profile->name, "cmu41");
    EXPECT_DOUBLE_EQ(ranked.front().score(), 1.0);

    const int lsho = m.find("LSHO"), lwra = m.find("LWRA"), lwrb = m.find("LWRB"), lhee = m.find("LHEE");
    const std::size_t shoulder = std::size_t(c.map[hn::SkeletonRole::left_shoulder]);
    const std::size_t wrist = std::size_t(c.map[hn::SkeletonRole::left_wrist]);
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
    const MarkerTake clean = hn::synthesize_markers(c.take, c.map, c.placement);
    hn::SynthOptions o;
    o.noise_mm = 2.0;
    o.seed = 7;
    const MarkerTake a = hn::synthesize_markers(c.take, c.map, c.placement, o);
    const MarkerTake b = hn::synthesize_markers(c.take, c.map, c.placement, o);
    o.seed = 8;
    const MarkerTake other = hn::synthesize_markers(c.take, c.map, c.placement, o);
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
    hn::SynthOptions o;
    o.gaps = hn::parse_gap_spec("LWRA:1.0:0.5,random:4:0.25");
    ASSERT_EQ(o.gaps.size(), 5u);
    const MarkerTake m = hn::synthesize_markers(c.take, c.map, c.placement, o);
    const std::size_t lwra = std::size_t(m.find("LWRA"));
    EXPECT_TRUE(m.visible(119, lwra));
    for (std::size_t f = 120; f < 180; ++f) EXPECT_FALSE(m.visible(f, lwra)) << f;  // 120 Hz: frames 120-179
    EXPECT_TRUE(m.visible(180, lwra));
    std::size_t missing = 0;
    for (std::size_t mk = 0; mk < m.marker_count(); ++mk) missing += gap_stats(m, mk).missing_frames;
    EXPECT_LE(missing, 60u + 4u * 30u);   // random gaps may overlap
    EXPECT_GE(missing, 60u + 30u);
    const MarkerTake again = hn::synthesize_markers(c.take, c.map, c.placement, o);
    for (std::size_t i = 0; i < m.positions().size(); ++i)
        ASSERT_EQ(std::isnan(m.positions()[i]), std::isnan(again.positions()[i]));

    EXPECT_THROW(hn::parse_gap_spec("LWRA:1.0"), FormatError);
    EXPECT_THROW(hn::parse_gap_spec("random:2.5:0.1"), FormatError);
    EXPECT_THROW(hn::parse_gap_spec("LWRA:x:0.1"), FormatError);
    o.gaps = hn::parse_gap_spec("NOPE:0:0.1");
    EXPECT_THROW(hn::synthesize_markers(c.take, c.map, c.placement, o), FormatError);
}

namespace {

struct Stat {
    double sum2 = 0.0, worst = 0.0;
    std::size_t n = 0;
    void add(double v) { sum2 += v * v, worst = std::max(worst, v), ++n; }
    double rms() const { return n ? std::sqrt(sum2 / double(n)) : 0.0; }
};

// The HN model of markers synthesized with `placement` against the HN model of the skeleton's
// joints, per element (positions in m after moving the joints' floor origin into the markers'
// floor frame, directions in deg). Arm normals are compared only where the elbow is more than
// 10 cm off the shoulder-wrist line; `worst_excess` is their worst error minus atan(0.035 / h),
// the tilt the lateral elbow marker gives the marker plane.
struct MarkersAgainstJoints {
    std::array<Stat, hn::kHnElementCount> stat{};
    double worst_excess = -1e9;
    std::size_t arm_frames = 0;
    std::string chosen_set;
    double floor_shift_m = 0.0;
    double rms(hn::HnElement e) const { return stat[std::size_t(e)].rms(); }
    double worst(hn::HnElement e) const { return stat[std::size_t(e)].worst; }
};

MarkersAgainstJoints compare_markers_with_joints(const Cmu& c, const hn::MarkerPlacement& placement) {
    MarkersAgainstJoints r;
    const hn::HumanTake markers = hn::build_human_take(hn::synthesize_markers(c.take, c.map, placement));
    const hn::HumanTake joints = hn::skeleton_human_take(c.take);
    EXPECT_EQ(markers.hn.size(), joints.hn.size());
    r.chosen_set = markers.marker_set.profile.name;
    const Eigen::Vector3d shift = markers.calibration.to_floor(joints.calibration.origin);
    r.floor_shift_m = shift.norm();
    const int sho[2] = {joints.markers.find("LSHOULDER"), joints.markers.find("RSHOULDER")};
    const int elb[2] = {joints.markers.find("LELBOW"), joints.markers.find("RELBOW")};
    const int wri[2] = {joints.markers.find("LWRIST"), joints.markers.find("RWRIST")};
    for (std::size_t f = 0; f < std::min(markers.hn.size(), joints.hn.size()); ++f) {
        for (std::size_t e = 0; e < hn::kHnElementCount; ++e) {
            const hn::HnElement el = hn::HnElement(e);
            EXPECT_TRUE(markers.hn[f].is_valid(el)) << f << " " << hn::hn_element_name(el);
            if (!markers.hn[f].is_valid(el)) return r;
            const Eigen::Vector3d a = markers.hn[f][el], b = joints.hn[f][el];
            if (el == hn::HnElement::left_arm_normal || el == hn::HnElement::right_arm_normal) {
                const int side = el == hn::HnElement::left_arm_normal ? 0 : 1;
                const Eigen::Vector3d S = joints.markers.at(f, std::size_t(sho[side]));
                const Eigen::Vector3d E = joints.markers.at(f, std::size_t(elb[side]));
                const Eigen::Vector3d W = joints.markers.at(f, std::size_t(wri[side]));
                const double h = (E - S).cross((W - S).normalized()).norm();
                if (h < 0.10) continue;
                const double bound = std::atan(0.035 / h) * 180.0 / std::numbers::pi;
                r.worst_excess = std::max(r.worst_excess, angle_deg(a, b) - bound);
                ++r.arm_frames;
            }
            r.stat[e].add(hn::hn_element_is_direction(el) ? angle_deg(a, b) : (a - shift - b).norm());
        }
    }
    for (std::size_t e = 0; e < hn::kHnElementCount; ++e)
        std::printf("%-20s rms %8.4f  max %8.4f %s\n", std::string(hn::hn_element_name(hn::HnElement(e))).c_str(), r.stat[e].rms(),
                    r.stat[e].worst, hn::hn_element_is_direction(hn::HnElement(e)) ? "deg" : "m");
    std::printf("arm normals: %zu frames with h > 10 cm, worst error minus bound %.2f deg\n", r.arm_frames, r.worst_excess);
    return r;
}

}  // namespace

// Markers synthesized from CMU 01_01 and their HN model (the marker pipeline with its default
// cleaning: RTS fill, 6 Hz zero-phase low-pass) against the HN model of the same skeleton's joints.
// They differ by construction, since markers sit on the skin and joints inside; the bounds follow
// from the cmu41 placement (samples/markersets/cmu41.json):
// - floor origin: the marker feet (heel, ankle, toe, MT5 centroid) sit 2 cm behind and 1.5 cm
//   lateral of the ankle-toe midpoint, so the two floor frames are shifted; positions are compared
//   after expressing the joints' origin in the markers' floor frame (the rotations agree: the
//   offsets are mirror-symmetric);
// - head and hands: the head-band and wrist-bar centroids are the head centre and the wrist joint,
//   so what is left is the low-pass filter on the markers (fast punches and jumps in 01_01);
// - feet and CoM: the foot centroid is 2 cm from the joints' foot point, the waist centroid 3 cm
//   behind the hip joints' midpoint (Harrington's ASIS/PSIS positions);
// - forearm: the elbow marker is 3.5 cm lateral of the elbow joint, over a 20 cm forearm: up to
//   atan(3.5 / 20) = 10 deg;
// - arm plane normal: that lateral offset is along the normal itself, so the plane through the
//   markers tilts by atan(3.5 cm / h), h the distance of the elbow from the shoulder-wrist line: a
//   few degrees for a bent arm, anything for a straight one (where the normal is undefined and
//   held). Compared where h > 10 cm: within atan(0.035 / h) + 4 deg (measured + 2.8 deg: the
//   shoulder marker 4 cm above the joint and the low-pass);
// - foot directions: the heel -> toe/MT5 line vs the joints' foot axis, 3 deg apart at rest (MT5
//   is lateral); on the jumps the foot pitches and rolls and the two lines project differently on
//   the floor (worst 29 deg, one frame of a landing).
TEST(SynthMarkers, HnOfTheMarkersAgreesWithTheHnOfTheJoints) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("01_01.bvh"));
    const Cmu c = load_cmu(path);
    const MarkersAgainstJoints r = compare_markers_with_joints(c, c.placement);
    EXPECT_EQ(r.chosen_set, "cmu41");
    EXPECT_LT(r.floor_shift_m, 0.05);
    const double worst_excess = r.worst_excess;
    const std::size_t arm_frames = r.arm_frames;

    auto rms = [&](hn::HnElement e) { return r.rms(e); };
    auto worst = [&](hn::HnElement e) { return r.worst(e); };
    // Measured (01_01, 2751 frames): head 1.4 / 9.1 mm, hands 1.8 / 8.4 mm (rms / max).
    for (hn::HnElement e : {hn::HnElement::head_position, hn::HnElement::left_hand, hn::HnElement::right_hand}) {
        EXPECT_LT(rms(e), 0.003) << hn::hn_element_name(e);
        EXPECT_LT(worst(e), 0.015) << hn::hn_element_name(e);
    }
    // Head, chest, waist: 0.2-0.6 deg rms, 1.9-3.9 deg worst.
    for (hn::HnElement e : {hn::HnElement::head_forward, hn::HnElement::chest_normal, hn::HnElement::waist_forward}) {
        EXPECT_LT(rms(e), 1.0) << hn::hn_element_name(e);
        EXPECT_LT(worst(e), 5.0) << hn::hn_element_name(e);
    }
    // Forearms: the elbow marker's offset shows, 10.0 deg rms, 11.4 worst; atan(0.035/0.197) = 10.1.
    for (hn::HnElement e : {hn::HnElement::left_forearm, hn::HnElement::right_forearm}) {
        EXPECT_GT(rms(e), 8.0) << hn::hn_element_name(e);
        EXPECT_LT(worst(e), 12.5) << hn::hn_element_name(e);
    }
    EXPECT_GT(arm_frames, 2000u);
    EXPECT_LT(worst_excess, 4.0);
    // Feet 2.5 cm rms, 4.5 cm worst; foot directions 3.8-4.4 deg rms; CoM 3.4 cm rms, 5.7 cm worst.
    for (hn::HnElement e : {hn::HnElement::left_foot, hn::HnElement::right_foot}) {
        EXPECT_LT(rms(e), 0.03) << hn::hn_element_name(e);
        EXPECT_LT(worst(e), 0.05) << hn::hn_element_name(e);
    }
    for (hn::HnElement e : {hn::HnElement::left_foot_forward, hn::HnElement::right_foot_forward}) {
        EXPECT_LT(rms(e), 5.0) << hn::hn_element_name(e);
        EXPECT_LT(worst(e), 30.0) << hn::hn_element_name(e);
    }
    EXPECT_LT(rms(hn::HnElement::com), 0.04);
    EXPECT_LT(worst(hn::HnElement::com), 0.06);
}

// The same with the OpenSim tutorial set's placement (samples/markersets/opensim_tutorial.json):
// no hand markers, no back or front-of-head markers, thigh and shank clusters.
TEST(SynthMarkers, OpenSimTutorialMarkersGiveTheHnOfTheJoints) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("01_01.bvh"));
    const Cmu c = load_cmu(path);
    const hn::MarkerPlacement placement = hn::find_marker_placement("opensim_tutorial");
    ASSERT_EQ(placement.markers.size(), 41u);
    const MarkerTake m = hn::synthesize_markers(c.take, c.map, placement);
    const auto ranked = hn::rank_marker_sets(m.names(), hn::builtin_marker_sets());
    EXPECT_EQ(ranked.front().profile->name, "opensim_tutorial");
    EXPECT_DOUBLE_EQ(ranked.front().score(), 1.0);
    const MarkersAgainstJoints r = compare_markers_with_joints(c, placement);
    EXPECT_EQ(r.chosen_set, "opensim_tutorial");
    EXPECT_LT(r.floor_shift_m, 0.05);
    // Measured (01_01, 2751 frames), rms / worst. Head 19.3 / 26.6 mm: by construction, the
    // centroid of the temples (0.4 of the way from the head joint to the top, 2 cm ahead) and of
    // Top.Head sits 0.1 head lengths above and 1.3 cm ahead of the joints' head centre.
    EXPECT_LT(r.rms(hn::HnElement::head_position), 0.025);
    EXPECT_LT(r.worst(hn::HnElement::head_position), 0.032);
    // No hand markers: the wrist bar's midpoint is the wrist joint; 6.2-6.3 / 14.8 mm from the
    // low-pass on the punches and the floor frames' small difference (it is built from the feet).
    for (hn::HnElement e : {hn::HnElement::left_hand, hn::HnElement::right_hand}) {
        EXPECT_LT(r.rms(e), 0.008) << hn::hn_element_name(e);
        EXPECT_LT(r.worst(e), 0.02) << hn::hn_element_name(e);
    }
    // Head (temples and top of head), chest (acromia and sternum), waist (ASIS and sacrum):
    // 0.21-0.50 deg rms, 1.9-3.8 deg worst, as good as the cmu41 set's head band and chest plane.
    for (hn::HnElement e : {hn::HnElement::head_forward, hn::HnElement::chest_normal, hn::HnElement::waist_forward}) {
        EXPECT_LT(r.rms(e), 1.0) << hn::hn_element_name(e);
        EXPECT_LT(r.worst(e), 5.0) << hn::hn_element_name(e);
    }
    // The same lateral elbow marker as cmu41: forearms 9.9-10.2 / 11.4 deg, arm normals within
    // atan(0.035 / h) + 2.7 deg.
    for (hn::HnElement e : {hn::HnElement::left_forearm, hn::HnElement::right_forearm}) {
        EXPECT_GT(r.rms(e), 8.0) << hn::hn_element_name(e);
        EXPECT_LT(r.worst(e), 12.5) << hn::hn_element_name(e);
    }
    EXPECT_GT(r.arm_frames, 2000u);
    EXPECT_LT(r.worst_excess, 4.0);
    // Feet: heel, midfoot, toe tip centroid 1.3-1.5 / 3.0 cm from the joints' foot point; foot
    // directions heel -> toe tip 1.9-2.1 / 15.6 deg; CoM (from the ASIS and sacrum) 2.0 / 3.9 cm.
    for (hn::HnElement e : {hn::HnElement::left_foot, hn::HnElement::right_foot}) {
        EXPECT_LT(r.rms(e), 0.02) << hn::hn_element_name(e);
        EXPECT_LT(r.worst(e), 0.035) << hn::hn_element_name(e);
    }
    for (hn::HnElement e : {hn::HnElement::left_foot_forward, hn::HnElement::right_foot_forward}) {
        EXPECT_LT(r.rms(e), 3.0) << hn::hn_element_name(e);
        EXPECT_LT(r.worst(e), 20.0) << hn::hn_element_name(e);
    }
    EXPECT_LT(r.rms(hn::HnElement::com), 0.025);
    EXPECT_LT(r.worst(hn::HnElement::com), 0.045);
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

    // The skeleton's own HN model, from the BVH directly: as many frames.
    ASSERT_EQ(test::run_command(cli + " hn " + quoted(path) + " -o " + quoted(dir + "/hn_joints.csv"), &out), 0) << out;
    EXPECT_NE(out.find("skeleton map cmu_bvh"), std::string::npos) << out;
    std::ifstream joints_csv(dir + "/hn_joints.csv");
    lines = 0;
    for (std::string line; std::getline(joints_csv, line);) ++lines;
    EXPECT_EQ(lines, 2752u);

    // --duration keeps the first seconds after the T-pose: 2 s at 120 Hz are 241 frames, and the
    // first frame's markers are the whole take's.
    ASSERT_EQ(test::run_command(cli + " synth-markers " + quoted(path) + " --duration 2 -o " + quoted(dir + "/first2s.trc"), &out), 0)
        << out;
    const MarkerTake first = read_marker_file(dir + "/first2s.trc");
    EXPECT_EQ(first.frame_count(), 241u);
    ASSERT_EQ(first.marker_count(), c3d.marker_count());
    const MarkerTake whole = read_marker_file(dir + "/01_01.c3d");
    const std::size_t lelb = std::size_t(first.find("LELB"));
    // The C3D is Z-up ((x, y, z) -> (x, -z, y)); both are in mm, the TRC to 5 decimals.
    EXPECT_NEAR(first.at(0, lelb).x(), whole.at(0, lelb).x(), 1e-3);
    EXPECT_NEAR(first.at(0, lelb).y(), whole.at(0, lelb).z(), 1e-3);

    // Refusals: exit 2, one line naming what was wrong, no output file.
    EXPECT_EQ(test::run_command(cli + " synth-markers " + quoted(path) + " --gaps LELB:2 -o " + quoted(dir + "/bad.trc"), &out), 2);
    EXPECT_NE(out.find("--gaps"), std::string::npos) << out;
    EXPECT_EQ(test::run_command(cli + " synth-markers " + quoted(path) + " --markerset nope -o " + quoted(dir + "/bad.trc"), &out), 2);
    EXPECT_NE(out.find("nope"), std::string::npos) << out;
    EXPECT_FALSE(std::filesystem::exists(dir + "/bad.trc"));
    std::filesystem::remove_all(dir);
}

TEST(SynthMarkers, PlacementErrorsNameTheKey) {
    try {
        hn::parse_marker_placement(R"({"name": "lab", "landmarks": {}})", "lab.json");  // a profile without placement data
        FAIL() << "expected a FormatError";
    } catch (const FormatError& e) {
        EXPECT_NE(std::string(e.what()).find("has no 'placement'"), std::string::npos) << e.what();
    }
    const char* bad_role = R"({"name": "x", "placement": {"A": {"on": "tail", "offset": [0, 0, 0]}}})";
    const char* bad_offset = R"({"name": "x", "placement": {"A": {"on": "head", "offset": [0, 0, 2]}}})";
    const char* bad_at = R"({"name": "x", "placement": {"A": {"on": "head", "at": ["head", "neck"]}}})";
    const char* unknown_key = R"({"name": "x", "placement": {"A": {"on": "head", "offest": [0, 0, 0]}}})";
    for (const char* text : {bad_role, bad_offset, bad_at, unknown_key}) {
        try {
            hn::parse_marker_placement(text, "lab.json");
            FAIL() << "expected a FormatError for " << text;
        } catch (const FormatError& e) {
            const std::string msg = e.what();
            EXPECT_EQ(msg.rfind("lab.json: key 'placement.A", 0), 0u) << msg;
            EXPECT_EQ(msg.find('\n'), std::string::npos);
        }
    }
    EXPECT_EQ(hn::find_marker_placement("plug_in_gait").markers.size(), 39u);
    EXPECT_EQ(hn::find_marker_placement("cmu41").markers.size(), 41u);
}
