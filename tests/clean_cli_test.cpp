// `mimic clean` end to end: the cleaned take against ground truth (markers synthesized on a CMU
// BVH take, with gaps cut at random), the fill marks surviving the C3D output, a real take left
// untouched where nothing is missing, the per-marker JSON report, and the refusals.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "formats/c3d_reader.hpp"
#include "formats/capture_file.hpp"
#include "test_support.hpp"

using mimic::test::cli_path;
using mimic::test::run_command;

namespace {

std::string quoted(const std::string& s) { return "'" + s + "'"; }

std::string mimic_cmd(const std::string& args) { return quoted(cli_path()) + " " + args + " 2>&1"; }

// RMS error (m) of `cleaned` against `truth` over the samples missing in `cut` and seen in
// `cleaned`; `count` gets how many there were.
double fill_rms(const mimic::MarkerTake& truth, const mimic::MarkerTake& cut, const mimic::MarkerTake& cleaned,
                std::size_t& count) {
    double sum2 = 0.0;
    count = 0;
    for (std::size_t f = 0; f < truth.frame_count(); ++f)
        for (std::size_t m = 0; m < truth.marker_count(); ++m) {
            if (cut.visible(f, m) || !cleaned.visible(f, m)) continue;
            sum2 += (cleaned.at(f, m) - truth.at(f, m)).squaredNorm();
            ++count;
        }
    return count ? std::sqrt(sum2 / double(count)) : 0.0;
}

}  // namespace

TEST(CliClean, RefillsGapsCutFromSynthesizedMarkersAndMarksThem) {
    MIMIC_REQUIRE_FILE(bvh, mimic::test::debian_bvh("01_01.bvh"));
    const std::string dir = mimic::test::temp_dir("clean_synth");
    const std::string truth_c3d = dir + "/truth.c3d", gaps_c3d = dir + "/gaps.c3d";
    const std::string segments_c3d = dir + "/segments.c3d", smoother_c3d = dir + "/smoother.c3d", report = dir + "/r.json";
    std::string out;
    const std::string synth = "synth-markers " + quoted(bvh) + " --markerset cmu41 --duration 10 ";
    ASSERT_EQ(run_command(mimic_cmd(synth + "-o " + quoted(truth_c3d)), &out), 0) << out;
    ASSERT_EQ(run_command(mimic_cmd(synth + "--gaps random:30:0.5 --seed 3 -o " + quoted(gaps_c3d)), &out), 0) << out;
    ASSERT_EQ(run_command(mimic_cmd("clean " + quoted(gaps_c3d) + " --no-low-pass --json " + quoted(report) + " -o " +
                                    quoted(segments_c3d)),
                          &out),
              0)
        << out;
    ASSERT_EQ(run_command(mimic_cmd("clean " + quoted(gaps_c3d) + " --fill smoother --no-low-pass -o " + quoted(smoother_c3d)), &out), 0)
        << out;

    const mimic::MarkerTake truth = mimic::read_marker_file(truth_c3d), cut = mimic::read_marker_file(gaps_c3d);
    const mimic::MarkerTake segments = mimic::read_marker_file(segments_c3d), smoother = mimic::read_marker_file(smoother_c3d);
    ASSERT_EQ(truth.frame_count(), 1201u);
    std::size_t cut_samples = 0;
    for (std::size_t f = 0; f < cut.frame_count(); ++f)
        for (std::size_t m = 0; m < cut.marker_count(); ++m) cut_samples += !cut.visible(f, m);
    ASSERT_GT(cut_samples, 1000u);  // 30 gaps of 0.5 s (60 frames), some overlapping

    // Every cut sample is back, marked filled in the C3D output (residual 0), and nothing else is
    // marked or moved: without the low-pass the measured samples are the input's float32 values.
    std::size_t back = 0, marked = 0, moved = 0;
    for (std::size_t f = 0; f < cut.frame_count(); ++f)
        for (std::size_t m = 0; m < cut.marker_count(); ++m) {
            back += !cut.visible(f, m) && segments.visible(f, m);
            marked += segments.filled(f, m);
            if (cut.visible(f, m)) {
                EXPECT_FALSE(segments.filled(f, m));
                moved += !(segments.at(f, m) == cut.at(f, m));
            }
        }
    EXPECT_EQ(back, cut_samples);
    EXPECT_EQ(marked, cut_samples);
    EXPECT_EQ(moved, 0u);

    // The virtual markers ride rigidly on their bones, so the segment fill is within a millimetre
    // where the smoother, bridging 0.5 s of walking from both sides, is off by centimetres.
    std::size_t n_segments = 0, n_smoother = 0;
    const double e_segments = fill_rms(truth, cut, segments, n_segments), e_smoother = fill_rms(truth, cut, smoother, n_smoother);
    std::printf("0.5 s gaps in synthesized 01_01: segments %.3f mm RMS over %zu samples, smoother %.2f mm over %zu\n",
                1e3 * e_segments, n_segments, 1e3 * e_smoother, n_smoother);
    // Head, thorax and pelvis markers have three mates on the same bone: rebuilt to a few um. The
    // knee, shank and foot markers have two, the third across a joint: a few tenths of a mm.
    std::size_t rigid_cluster_markers = 0;
    for (const char* name : {"LFHD", "RFHD", "LBHD", "RBHD", "C7", "T10", "CLAV", "STRN", "RBAC", "LFWT", "RFWT", "LBWT", "RBWT"}) {
        const std::size_t m = std::size_t(cut.find(name));
        double sum2 = 0.0;
        std::size_t n = 0;
        for (std::size_t f = 0; f < cut.frame_count(); ++f)
            if (!cut.visible(f, m)) sum2 += (segments.at(f, m) - truth.at(f, m)).squaredNorm(), ++n;
        if (n == 0) continue;
        ++rigid_cluster_markers;
        EXPECT_LT(std::sqrt(sum2 / double(n)), 5e-5) << name;
    }
    EXPECT_GE(rigid_cluster_markers, 5u);
    EXPECT_EQ(n_segments, cut_samples);
    EXPECT_LT(e_segments, 0.5e-3);
    EXPECT_GT(e_smoother, 5e-3);

    // The report counts the same samples, marker by marker.
    const auto j = nlohmann::json::parse(mimic::test::slurp(report));
    EXPECT_EQ(j["frames"], 1201);
    EXPECT_EQ(j["total"]["missing_before"], cut_samples);
    EXPECT_EQ(j["total"]["by_segment"].get<std::size_t>() + j["total"]["by_smoother"].get<std::size_t>(), cut_samples);
    EXPECT_EQ(j["total"]["missing_after"], 0);
    EXPECT_GT(j["total"]["by_segment"].get<std::size_t>(), j["total"]["by_smoother"].get<std::size_t>());
    EXPECT_EQ(j["markers"].size(), 41u);
    EXPECT_EQ(j["low_passed"], false);
    EXPECT_EQ(j["options"], "gaps: segments (fast) then RTS up to 1 s; low-pass: none");
}

TEST(CliClean, KeepsTheCmuTakeAndItsLabFillsWhereNothingIsMissing) {
    // CMU 02_05 misses RSHN in frames 0-2 only; with --fill none --no-low-pass the output is the
    // input, its lab fills (C3D residual 0) still marked; with the defaults RSHN's three frames
    // come from its segment and the rest is low-passed.
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file("mocap/cmu_02_05.c3d"));
    const std::string dir = mimic::test::temp_dir("clean_cmu");
    const std::string same = dir + "/same.c3d", cleaned = dir + "/cleaned.trc";
    std::string out;
    ASSERT_EQ(run_command(mimic_cmd("clean " + quoted(path) + " --fill none --no-low-pass -o " + quoted(same)), &out), 0) << out;
    const mimic::MarkerTake raw = mimic::read_c3d(path), copy = mimic::read_c3d(same);
    ASSERT_EQ(copy.positions().size(), raw.positions().size());
    std::size_t differ = 0, filled = 0;
    for (std::size_t i = 0; i < raw.positions().size(); ++i)
        differ += !(raw.positions()[i] == copy.positions()[i]) && !(std::isnan(raw.positions()[i]) && std::isnan(copy.positions()[i]));
    for (std::size_t f = 0; f < raw.frame_count(); ++f)
        for (std::size_t m = 0; m < raw.marker_count(); ++m) filled += copy.filled(f, m) && raw.filled(f, m);
    EXPECT_EQ(differ, 0u);
    EXPECT_EQ(filled, 550u);
    const std::size_t rshn = std::size_t(raw.find("RSHN"));
    EXPECT_FALSE(copy.visible(0, rshn));

    ASSERT_EQ(run_command(mimic_cmd("clean " + quoted(path) + " -o " + quoted(cleaned)), &out), 0) << out;
    EXPECT_NE(out.find("550 samples of 8 markers filled by the file's writer"), std::string::npos) << out;
    EXPECT_NE(out.find("cleaning: 3 missing samples filled (3 from rigid segments, 0 by the RTS smoother"), std::string::npos) << out;
    EXPECT_NE(out.find("RSHN             3           0           3            0              0\n"), std::string::npos) << out;
    EXPECT_NE(out.find("trc cannot mark the filled samples"), std::string::npos) << out;
    const mimic::MarkerTake trc = mimic::read_marker_file(cleaned);
    EXPECT_EQ(trc.frame_count(), 1854u);
    EXPECT_TRUE(trc.visible(0, std::size_t(trc.find("RSHN"))));
    // The low-pass moved the samples by a fraction of a millimetre, not more (6 Hz, a 120 Hz take).
    double worst = 0.0;
    for (std::size_t f = 3; f < raw.frame_count(); ++f)
        worst = std::max(worst, (trc.at(f, rshn) - raw.at(f, rshn)).norm());
    EXPECT_GT(worst, 1e-5);
    EXPECT_LT(worst, 0.02);
}

TEST(CliClean, RefusesWhatTheTakeCannotHonourAndWritesNothing) {
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file("mocap/pig_movement_trial.c3d"));
    const std::string dir = mimic::test::temp_dir("clean_refuse");
    const std::string output = dir + "/x.c3d";
    std::string out;
    // A cutoff at the Nyquist frequency of the 120 Hz trial: status 2, the file and the rate named.
    EXPECT_EQ(run_command(mimic_cmd("clean " + quoted(path) + " --cutoff 60 -o " + quoted(output)), &out), 2) << out;
    EXPECT_NE(out.find("pig_movement_trial.c3d: low-pass cutoff 60 Hz must lie between 0 and the Nyquist frequency of "
                       "this 120 Hz take (60 Hz)"),
              std::string::npos)
        << out;
    // An odd order is a usage error (status 1), said before the take is read.
    EXPECT_EQ(run_command(mimic_cmd("clean " + quoted(path) + " --filter-order 3 -o " + quoted(output)), &out), 1) << out;
    EXPECT_NE(out.find("the order must be even, 2 to 16, got 3"), std::string::npos) << out;
    EXPECT_EQ(run_command(mimic_cmd("clean " + quoted(path) + " --fill rigid -o " + quoted(output)), &out), 1) << out;
    EXPECT_EQ(run_command(mimic_cmd("clean " + quoted(path) + " -o " + quoted(dir + "/x.bvh")), &out), 2) << out;
    EXPECT_NE(out.find("output must end in .c3d, .trc or .csv"), std::string::npos) << out;
    EXPECT_FALSE(std::filesystem::exists(output));
    EXPECT_FALSE(std::filesystem::exists(dir + "/x.bvh"));
    // hn takes the same flags, and a skeleton take refuses them.
    MIMIC_REQUIRE_FILE(bvh, mimic::test::debian_bvh("01_01.bvh"));
    EXPECT_EQ(run_command(mimic_cmd("hn " + quoted(bvh) + " --cutoff 12 -o " + quoted(dir + "/hn.csv")), &out), 2) << out;
    EXPECT_NE(out.find("the cleaning options are for marker takes"), std::string::npos) << out;
    EXPECT_FALSE(std::filesystem::exists(dir + "/hn.csv"));
}
