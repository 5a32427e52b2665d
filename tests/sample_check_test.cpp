// Impossible samples (src/capture/sample_check.hpp; issue 16 item 2): copies of real shared takes
// with one sample spoilt, 10 km off (C3D, written by our own writer), 1e308 and NaN (TRC, one cell
// of the OpenSim walk edited): `inspect` names the marker and frame, `retarget` comes out as it
// does for the clean take, and with the check off `hn` refuses naming the sample. Also: nothing is
// flagged on the five shared takes or on Debian's CMU BVH takes through synth-markers; a label
// that is never measured is not bound; a C3D in "km" is refused.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "formats/c3d_reader.hpp"
#include "formats/c3d_writer.hpp"
#include "formats/capture_file.hpp"
#include "src/capture/sample_check.hpp"
#include "tests/test_support.hpp"

namespace mimic {
namespace {

namespace fs = std::filesystem;
using test::cli_path;
using test::quoted;
using test::run_command;

std::string mimic_cli(const std::string& args) { return quoted(cli_path()) + " " + args; }

nlohmann::json inspect_json(const std::string& file) {
    std::string out;
    EXPECT_EQ(run_command(mimic_cli("inspect --json " + quoted(file) + " 2>/dev/null"), &out), 0) << out;
    return nlohmann::json::parse(out);
}

// One marker's entry of `inspect --json`.
nlohmann::json marker_entry(const nlohmann::json& j, const std::string& name) {
    for (const auto& m : j["markers"])
        if (m["name"] == name) return m;
    ADD_FAILURE() << "no marker " << name;
    return {};
}

std::size_t impossible_total(const nlohmann::json& j) {
    std::size_t n = 0;
    for (const auto& m : j["markers"]) n += m["impossible_samples"].get<std::size_t>();
    return n;
}

struct Retargeted {
    std::string text;  // stdout and stderr
    nlohmann::json metrics;
    std::vector<std::vector<double>> head;  // targets.csv head_x, head_y, head_z per frame
};

Retargeted retarget(const std::string& take, const std::string& out) {
    Retargeted r;
    // Feet fixed: the comparison is of the human side's targets, on the same stack either way.
    EXPECT_EQ(run_command(mimic_cli("retarget " + quoted(take) + " --robot hrp2 --mode feet-fixed -o " + quoted(out)), &r.text), 0)
        << r.text;
    std::ifstream(out + "/metrics.json") >> r.metrics;
    std::ifstream csv(out + "/targets.csv");
    std::string line;
    std::getline(csv, line);
    std::vector<std::string> header;
    for (std::stringstream s(line); std::getline(s, line, ',');) header.push_back(line);
    const auto col = std::size_t(std::find(header.begin(), header.end(), "head_x") - header.begin());
    EXPECT_LT(col, header.size());
    while (std::getline(csv, line)) {
        std::vector<double> cells;
        for (std::stringstream s(line); std::getline(s, line, ',');) cells.push_back(line.empty() ? NAN : std::atof(line.c_str()));
        r.head.push_back({cells[col], cells[col + 1], cells[col + 2]});
    }
    return r;
}

double head_rms_m(const Retargeted& r) { return r.metrics["rms"]["head_position_m"]["total"].get<double>(); }

// Largest distance between the two runs' head targets (the HN head after cleaning and calibration).
double worst_head_target_gap_m(const Retargeted& a, const Retargeted& b) {
    EXPECT_EQ(a.head.size(), b.head.size());
    double worst = 0.0;
    for (std::size_t f = 0; f < a.head.size() && f < b.head.size(); ++f) {
        double sq = 0.0;
        for (int k = 0; k < 3; ++k) sq += std::pow(a.head[f][std::size_t(k)] - b.head[f][std::size_t(k)], 2);
        worst = std::max(worst, std::sqrt(sq));
    }
    return worst;
}

// The TRC text with one cell replaced: `marker`'s coordinate `axis` at data row `row` (0-based).
std::string edit_trc(const std::string& text, const std::string& marker, std::size_t row, std::size_t axis,
                     const std::string& value) {
    std::vector<std::string> lines;
    for (std::stringstream s(text); std::getline(s, lines.emplace_back());) {}
    std::vector<std::string> names;
    {
        std::stringstream s(lines.at(3));
        for (std::string cell; std::getline(s, cell, '\t');)
            if (!cell.empty() && cell != "\r") names.push_back(cell);
    }
    const auto m = std::size_t(std::find(names.begin(), names.end(), marker) - names.begin()) - 2;  // Frame#, Time
    std::size_t data = 0;
    for (std::size_t i = 5; i < lines.size(); ++i) {
        if (lines[i].find_first_not_of(" \t\r") == std::string::npos) continue;
        if (data++ != row) continue;
        std::vector<std::string> cells;
        for (std::stringstream s(lines[i]); std::getline(s, cells.emplace_back(), '\t');) {}
        cells.pop_back();
        cells.at(2 + 3 * m + axis) = value;
        std::string joined;
        for (std::size_t c = 0; c < cells.size(); ++c) joined += (c ? "\t" : "") + cells[c];
        lines[i] = joined;
        break;
    }
    std::string out;
    for (const auto& l : lines) out += l + "\n";
    return out;
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// The fastest step between consecutive visible samples of any track (largest axis), m/s.
double fastest_step_m_s(const MarkerTake& take) {
    double fastest = 0.0;
    for (std::size_t m = 0; m < take.marker_count(); ++m) {
        std::size_t last = SIZE_MAX;
        for (std::size_t f = 0; f < take.frame_count(); ++f) {
            if (!take.visible(f, m)) continue;
            if (last != SIZE_MAX)
                fastest = std::max(fastest, (take.at(f, m) - take.at(last, m)).cwiseAbs().maxCoeff() * take.rate_hz() /
                                                double(f - last));
            last = f;
        }
    }
    return fastest;
}

TEST(SampleCheck, NothingFlaggedOnTheSharedTakes) {
    for (const char* name : {"cmu_02_05.c3d", "opensim_blanks_for_missing.trc", "opensim_subject01_walk1.trc",
                             "pig_movement_trial.c3d", "pig_static_trial.c3d"}) {
        SCOPED_TRACE(name);
        MIMIC_REQUIRE_FILE(path, test::data_file(std::string("mocap/") + name));
        const MarkerTake take = read_marker_file(path);
        const auto start = std::chrono::steady_clock::now();
        EXPECT_EQ(capture::check_samples(take).samples.size(), 0u);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        std::cout << name << ": " << take.frame_count() << " frames x " << take.marker_count() << " markers checked in "
                  << ms << " ms\n";
        // Headroom, printed for docs/capture-cleaning.md: the fastest step between consecutive
        // samples of any track (largest axis, m/s; the speed check cuts nothing below 50), and
        // the lowest margin (m) of the volume at which the take still passes (10 by default).
        const double fastest = fastest_step_m_s(take);
        double margin_lo = -50.0, margin_hi = 10.0;
        for (int i = 0; i < 12; ++i) {
            capture::SampleCheckOptions o;
            o.max_speed_m_s = 1e6;
            o.volume_margin_m = 0.5 * (margin_lo + margin_hi);
            (capture::check_samples(take, o).samples.empty() ? margin_hi : margin_lo) = o.volume_margin_m;
        }
        std::cout << name << ": fastest step " << fastest << " m/s; passes down to a volume margin of " << margin_hi << " m\n";
        const double speed_hi = fastest;
        EXPECT_LT(speed_hi, 25.0);  // at least a factor 2 below the bound
        EXPECT_LT(margin_hi, 0.0);  // passes without the 10 m margin
    }
}

TEST(SampleCheck, NothingFlaggedOnDebianCmuBvhTakes) {
    const std::string dir = test::temp_dir("sample_check_bvh");
    for (const char* name : {"01_01.bvh", "01_03.bvh", "Boxing_Toes.bvh"}) {
        for (const char* set : {"cmu41", "plug_in_gait"}) {
            SCOPED_TRACE(std::string(name) + " " + set);
            MIMIC_REQUIRE_FILE(bvh, test::debian_bvh(name));
            const std::string trc = dir + "/" + name + "." + set + ".trc";
            std::string out;
            ASSERT_EQ(run_command(mimic_cli("synth-markers " + quoted(bvh) + " --markerset " + set + " -o " + quoted(trc)), &out), 0)
                << out;
            const MarkerTake take = read_marker_file(trc);
            EXPECT_GT(take.frame_count(), 2000u);
            EXPECT_EQ(capture::check_samples(take).samples.size(), 0u);
            const double fastest = fastest_step_m_s(take);
            std::cout << name << " " << set << ": fastest step " << fastest << " m/s\n";
            EXPECT_LT(fastest, 25.0);
        }
    }
    fs::remove_all(dir);
}

// The detector on tracks whose truth is known: motion near the bound passes, spikes do not.
TEST(SampleCheck, FastMotionPassesSpikesDoNot) {
    const double rate = 120.0;
    MarkerTake take({"FAST", "STILL", "A", "B"}, rate, 600);
    for (std::size_t f = 0; f < 600; ++f) {
        const double t = double(f) / rate;
        // 45 m/s at its fastest: a 0.5 m swing at 14.3 Hz, a pitcher's hand at release.
        const double w = 45.0 / 0.5;
        take.at(f, 0) = Eigen::Vector3d(0.5 * std::sin(w * t), 0.0, 1.5);
        take.at(f, 1) = Eigen::Vector3d(1.0, 2.0, 0.9);
        take.at(f, 2) = Eigen::Vector3d(0.0, 0.3 * t, 1.0);
        take.at(f, 3) = Eigen::Vector3d(0.2, 0.3 * t, 0.1);
    }
    EXPECT_EQ(capture::check_samples(take).samples.size(), 0u);

    take.at(100, 1).z() += 0.6;                         // one frame 0.6 m off: 72 m/s to get there and back
    take.at(300, 1).x() += 2.0, take.at(301, 1).x() += 2.0;  // two frames 2 m off
    const capture::SampleCheck c = capture::check_samples(take);
    ASSERT_EQ(c.samples.size(), 3u);
    EXPECT_EQ(c.samples[0].frame, 100u);
    EXPECT_EQ(c.samples[1].frame, 300u);
    EXPECT_EQ(c.samples[2].frame, 301u);
    for (const auto& s : c.samples) {
        EXPECT_EQ(s.marker, 1u);
        EXPECT_EQ(s.kind, capture::ImpossibleKind::too_fast);
    }
    EXPECT_EQ(c.per_marker, (std::vector<std::size_t>{0, 3, 0, 0}));
    EXPECT_EQ(capture::describe_impossible(take, c.samples[0]),
              "STILL, frame 101 (0.833 s): a jump of 600.0 mm off its track in 8 ms, more than a body moves (436.7 mm)");
}

// The shared Plug-in Gait standing trial, written back by our C3D writer, and a copy with LFHD 10 km
// off at frame index 250 (file frame 251). Today's main: exit 0, head RMS 29,254 mm, worst
// 248,257 mm, wrists 38.8 / 40.9 mm (clean: 0.00), inspect silent.
TEST(SampleCheck, TenKilometreSampleInARealC3dIsNamedAndFilled) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/pig_static_trial.c3d"));
    const std::string dir = test::temp_dir("sample_check_c3d");
    MarkerTake take = read_c3d(path);
    write_c3d(take, dir + "/clean.c3d");
    const int lfhd = take.find("LFHD");
    ASSERT_GE(lfhd, 0);
    take.at(250, std::size_t(lfhd)).x() += 10000.0;
    write_c3d(take, dir + "/far.c3d");

    const nlohmann::json j = inspect_json(dir + "/far.c3d");
    EXPECT_EQ(marker_entry(j, "LFHD")["impossible_samples"], 1);
    EXPECT_EQ(impossible_total(j), 1u);
    ASSERT_EQ(j["impossible_samples"]["count"], 1);
    const nlohmann::json& s = j["impossible_samples"]["listed"][0];
    EXPECT_EQ(s["marker"], "LFHD");
    EXPECT_EQ(s["frame"], 251);
    EXPECT_EQ(s["kind"], "outside the volume");
    std::string text;
    ASSERT_EQ(run_command(mimic_cli("inspect " + quoted(dir + "/far.c3d")), &text), 0);
    EXPECT_NE(text.find("LFHD, frame 251 (2.083 s): 9.99 km outside the take's capture volume"), std::string::npos) << text;
    EXPECT_EQ(impossible_total(inspect_json(dir + "/clean.c3d")), 0u);

    // `clean --json` counts it for LFHD, and the segment fill replaces it.
    ASSERT_EQ(run_command(mimic_cli("clean " + quoted(dir + "/far.c3d") + " -o " + quoted(dir + "/far.clean.c3d") +
                                    " --json " + quoted(dir + "/far.clean.json")), &text), 0) << text;
    const nlohmann::json cleaned = nlohmann::json::parse(test::slurp(dir + "/far.clean.json"));
    EXPECT_EQ(cleaned["total"]["rejected"], 1);
    EXPECT_EQ(cleaned["markers"]["LFHD"]["rejected"], 1);
    EXPECT_EQ(cleaned["markers"]["LFHD"]["by_segment"], 1);
    EXPECT_EQ(cleaned["markers"]["LFHD"]["missing_after"], 0);
    EXPECT_EQ(cleaned["rejected_samples"][0]["frame"], 251);

    // Measured: head RMS 0.0000 mm both, the head targets 0.002 mm apart at most.
    const Retargeted a = retarget(dir + "/clean.c3d", dir + "/out_clean"), b = retarget(dir + "/far.c3d", dir + "/out_far");
    EXPECT_NEAR(head_rms_m(b), head_rms_m(a), 1e-5);
    EXPECT_LT(b.metrics["worst"]["head_position_m"].get<double>(), 1e-4);
    EXPECT_LT(worst_head_target_gap_m(a, b), 1e-5);
    EXPECT_NE(b.text.find("mimic retarget: cleaning: 1 impossible sample treated as missing (1 outside the volume): LFHD, "
                          "frame 251 (2.083 s): 9.99 km outside the take's capture volume\n"),
              std::string::npos) << b.text;
    EXPECT_EQ(a.text.find("impossible"), std::string::npos) << a.text;
    fs::remove_all(dir);
}

// The OpenSim walk with Top.Head x = 1e308 mm at data row 75 (file frame 76). Today's main: exit 2,
// "calibration: no window of 30 frames ... where the head, pelvis and both feet are all seen".
TEST(SampleCheck, HugeTrcValueIsNamedAndFilled) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/opensim_subject01_walk1.trc"));
    const std::string dir = test::temp_dir("sample_check_trc_huge");
    write_text(dir + "/clean.trc", test::slurp(path));
    write_text(dir + "/huge.trc", edit_trc(test::slurp(path), "Top.Head", 75, 0, "1e308"));

    const nlohmann::json j = inspect_json(dir + "/huge.trc");
    EXPECT_EQ(marker_entry(j, "Top.Head")["impossible_samples"], 1);
    EXPECT_EQ(impossible_total(j), 1u);
    EXPECT_EQ(j["impossible_samples"]["listed"][0]["frame"], 76);
    EXPECT_EQ(j["impossible_samples"]["listed"][0]["why"],
              "Top.Head, frame 76 (1.250 s): 1e+305 m outside the take's capture volume");

    // The head target moves by 0.017 mm at most (the fill); the robot's head RMS, 22.04 against
    // 23.92 mm: this walk's wrists are out of HRP-2's reach (RMS 0.3-0.4 m) and the solver takes
    // another path on any change of the targets (a NaN filled in the shoulder gives 22.22 mm).
    const Retargeted a = retarget(dir + "/clean.trc", dir + "/out_clean"), b = retarget(dir + "/huge.trc", dir + "/out_huge");
    EXPECT_LT(worst_head_target_gap_m(a, b), 1e-4);
    EXPECT_NEAR(head_rms_m(b), head_rms_m(a), 3e-3);

    // The un-cleaned path: with the check off, the take is refused naming the sample.
    std::string text;
    EXPECT_EQ(run_command(mimic_cli("hn " + quoted(dir + "/huge.trc") + " --no-sample-check -o " + quoted(dir + "/hn.csv")), &text), 2);
    EXPECT_NE(text.find("huge.trc: Top.Head, frame 76 (1.250 s): 1e+305 m outside the take's capture volume"),
              std::string::npos) << text;
    EXPECT_FALSE(fs::exists(dir + "/hn.csv"));
    fs::remove_all(dir);
}

// R.Acromium x = NaN at data row 40 (file frame 41), its y and z numbers. Today's main: read as
// missing with a count-only warning, not named by inspect.
TEST(SampleCheck, NanBesideNumbersInTrcIsNamed) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/opensim_subject01_walk1.trc"));
    const std::string dir = test::temp_dir("sample_check_trc_nan");
    write_text(dir + "/clean.trc", test::slurp(path));
    write_text(dir + "/nan.trc", edit_trc(test::slurp(path), "R.Acromium", 40, 0, "NaN"));
    const nlohmann::json j = inspect_json(dir + "/nan.trc");
    EXPECT_EQ(marker_entry(j, "R.Acromium")["impossible_samples"], 1);
    EXPECT_EQ(impossible_total(j), 1u);
    EXPECT_EQ(j["impossible_samples"]["listed"][0]["why"], "R.Acromium, frame 41 (0.667 s): a non-finite coordinate in the file");
    // The targets of the filled take: the head 0.013 mm from the clean take's.
    const Retargeted a = retarget(dir + "/clean.trc", dir + "/out_clean"), b = retarget(dir + "/nan.trc", dir + "/out_nan");
    EXPECT_LT(worst_head_target_gap_m(a, b), 1e-4);
    EXPECT_NEAR(head_rms_m(b), head_rms_m(a), 3e-3);
    fs::remove_all(dir);
}

// CLAV labelled but never measured (every sample missing) in the Plug-in Gait standing trial.
// Today's main: "26 of 26 markers", then a chest normal invalid on all 498 frames.
TEST(SampleCheck, NeverMeasuredLabelIsNotBound) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/pig_static_trial.c3d"));
    const std::string dir = test::temp_dir("sample_check_clav");
    MarkerTake take = read_c3d(path);
    const int clav = take.find("CLAV");
    ASSERT_GE(clav, 0);
    for (std::size_t f = 0; f < take.frame_count(); ++f) take.set_missing(f, std::size_t(clav));
    write_c3d(take, dir + "/no_clav.c3d");
    std::string text;
    ASSERT_EQ(run_command(mimic_cli("hn " + quoted(dir + "/no_clav.c3d") + " -o " + quoted(dir + "/hn.csv")), &text), 0) << text;
    EXPECT_NE(text.find("25 of 26 markers (missing: CLAV; labelled but never measured, so not used: CLAV)"), std::string::npos)
        << text;
    EXPECT_NE(text.find("landmark chest_front: using STRN (first choice missing: CLAV labelled but never measured)"),
              std::string::npos) << text;
    std::ifstream csv(dir + "/hn.csv");
    std::string line;
    std::getline(csv, line);
    std::vector<std::string> header;
    for (std::stringstream s(line); std::getline(s, line, ',');) header.push_back(line);
    const auto col = std::size_t(std::find(header.begin(), header.end(), "chest_normal_valid") - header.begin());
    ASSERT_LT(col, header.size());
    std::size_t frames = 0, valid = 0;
    while (std::getline(csv, line)) {
        std::vector<std::string> cells;
        for (std::stringstream s(line); std::getline(s, cells.emplace_back(), ',');) {}
        ++frames;
        valid += cells.at(col) == "1";
    }
    EXPECT_EQ(frames, 498u);
    EXPECT_EQ(valid, 498u);
    fs::remove_all(dir);
}

// POINT:UNITS "km" (the writer's "mm" patched in place). Today's main: a warning, "assumed mm".
TEST(SampleCheck, UnknownC3dUnitsAreRefused) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/pig_static_trial.c3d"));
    const std::string dir = test::temp_dir("sample_check_km");
    std::vector<std::uint8_t> bytes = encode_c3d(read_c3d(path), {});
    const std::string record = "UNITS";
    const auto at = std::search(bytes.begin() + 512, bytes.end(), record.begin(), record.end());
    ASSERT_NE(at, bytes.end());
    // name, offset (2), type (1), dimension count (1), one dimension (1), then the characters.
    const auto value = at + std::ptrdiff_t(record.size() + 5);
    ASSERT_EQ(std::string(value, value + 2), "mm");
    value[0] = 'k';
    const std::string km = dir + "/km.c3d";
    std::ofstream(km, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    std::string text;
    EXPECT_EQ(run_command(mimic_cli("inspect " + quoted(km)), &text), 2);
    EXPECT_EQ(text, "mimic: error: " + km + ": POINT:UNITS 'km' is not a length unit mimic knows (mm, cm, dm, m, in): "
                    "refused rather than guessed\n");
    EXPECT_EQ(run_command(mimic_cli("retarget " + quoted(km) + " --robot hrp2 -o " + quoted(dir + "/out")), &text), 2);
    EXPECT_NE(text.find("POINT:UNITS 'km'"), std::string::npos) << text;
    EXPECT_FALSE(fs::exists(dir + "/out"));
    fs::remove_all(dir);
}

}  // namespace
}  // namespace mimic
