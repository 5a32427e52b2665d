// TRC and marker-CSV writers: round trips through the TRC reader and a CSV parser written here,
// the exact header lines, missing samples as empty cells, and atomic failure.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "formats/format_error.hpp"
#include "formats/marker_writers.hpp"
#include "formats/trc_reader.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using mimic::FormatError;
using mimic::MarkerTake;

namespace {

using mimic::test::slurp;

std::vector<std::string> split(const std::string& line, char sep) {
    std::vector<std::string> cells;
    std::size_t start = 0;
    while (true) {
        const auto p = line.find(sep, start);
        cells.push_back(line.substr(start, p == std::string::npos ? std::string::npos : p - start));
        if (p == std::string::npos) return cells;
        start = p + 1;
    }
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
}

// Largest |a - b| over samples visible in both; counts samples whose visibility differs.
struct Difference {
    double worst = 0.0;
    std::size_t visibility_mismatches = 0;
};
Difference compare(const MarkerTake& a, const MarkerTake& b) {
    Difference d;
    for (std::size_t f = 0; f < a.frame_count(); ++f)
        for (std::size_t m = 0; m < a.marker_count(); ++m) {
            if (a.visible(f, m) != b.visible(f, m)) {
                ++d.visibility_mismatches;
                continue;
            }
            if (a.visible(f, m)) d.worst = std::max(d.worst, (a.at(f, m) - b.at(f, m)).cwiseAbs().maxCoeff());
        }
    return d;
}

// No "<name>.tmp-*" sibling left behind by a failed write.
bool no_temporary_left(const std::string& dir) {
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().find(".tmp-") != std::string::npos) return false;
    return true;
}

// A temporary folder removed when the test ends.
struct ScratchDir {
    explicit ScratchDir(const std::string& tag) : path(mimic::test::temp_dir(tag)) {}
    ~ScratchDir() {
        std::error_code ignored;
        fs::remove_all(path, ignored);
    }
    std::string path;
};

const char* const walk1 = "mocap/opensim_subject01_walk1.trc";
const char* const blanks = "mocap/opensim_blanks_for_missing.trc";

}  // namespace

TEST(WriteTrc, RoundTripWithinPrintPrecision) {
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file(walk1));
    const MarkerTake take = mimic::read_trc(path);
    const ScratchDir scratch("write-trc");
    const std::string dir = scratch.path;
    struct Case { const char* units; int precision; double half_step_m; };
    for (Case c : {Case{"mm", 6, 0.5e-9}, Case{"m", 9, 0.5e-9}, Case{"cm", 3, 0.5e-5}, Case{"mm", 0, 0.5e-3}}) {
        SCOPED_TRACE(std::string(c.units) + " " + std::to_string(c.precision));
        const std::string out = dir + "/walk." + c.units + std::to_string(c.precision) + ".trc";
        mimic::write_trc(take, out, {c.units, c.precision});
        const MarkerTake back = mimic::read_trc(out);
        EXPECT_TRUE(back.provenance.warnings.empty());
        ASSERT_EQ(back.names(), take.names());
        EXPECT_EQ(back.rate_hz(), 60.0);
        EXPECT_EQ(back.first_frame, 1u);
        ASSERT_EQ(back.frame_count(), 151u);
        const Difference d = compare(take, back);
        EXPECT_EQ(d.visibility_mismatches, 0u);
        EXPECT_LE(d.worst, c.half_step_m * 1.0001);
        if (c.precision == 0) {
            EXPECT_GT(d.worst, 1e-4);  // precision 0 really rounds to whole mm
        }
    }
}

TEST(WriteTrc, HeaderLinesAndEmptyCellsForMissing) {
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file(blanks));
    MarkerTake take = mimic::read_trc(path);
    take.first_frame = 11;
    const ScratchDir scratch("write-trc-blanks");
    const std::string out = scratch.path + "/blanks.trc";
    mimic::write_trc(take, out);
    const auto lines = lines_of(slurp(out));
    ASSERT_EQ(lines.size(), 6u + 464u);
    EXPECT_EQ(lines[0], "PathFileType\t4\t(X/Y/Z)\tblanks.trc");
    EXPECT_EQ(lines[1], "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames");
    EXPECT_EQ(lines[2], "250\t250\t464\t40\tmm\t250\t11\t464");
    EXPECT_EQ(lines[3].substr(0, 25), "Frame#\tTime\tLTH3\t\t\tT10\t\t\t");
    EXPECT_EQ(lines[4].substr(0, 13), "\t\tX1\tY1\tZ1\tX2");
    EXPECT_TRUE(lines[5].empty());
    // Frame 1 has no sample at all: frame number, time, then 120 empty cells.
    EXPECT_EQ(lines[6], "11\t0" + std::string(120, '\t'));
    // Frame 58 (file line 64): LTH3 4302.32861 mm, printed with 6 decimals.
    EXPECT_EQ(lines[6 + 57].substr(0, 42), "68\t0.228\t4302.328610\t491.920590\t671.678710");
    const MarkerTake back = mimic::read_trc(out);
    EXPECT_EQ(back.first_frame, 11u);
    const Difference d = compare(take, back);
    EXPECT_EQ(d.visibility_mismatches, 0u);
    EXPECT_LE(d.worst, 0.5e-9);
    EXPECT_EQ(mimic::gap_stats(back, 0).missing_frames, 57u);
}

TEST(WriteMarkerCsv, ParsedBackMatchesExactly) {
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file(blanks));
    const MarkerTake take = mimic::read_trc(path);
    const ScratchDir scratch("write-csv");
    const std::string out = scratch.path + "/blanks.csv";
    mimic::write_marker_csv(take, out);
    const auto lines = lines_of(slurp(out));
    ASSERT_EQ(lines.size(), 1u + 464u);
    const auto header = split(lines[0], ',');
    ASSERT_EQ(header.size(), 1u + 3u * 40u);
    EXPECT_EQ(header[0], "time");
    EXPECT_EQ(header[1], "LTH3_x");
    EXPECT_EQ(header[3], "LTH3_z");
    EXPECT_EQ(header[120], "RKJC_z");

    std::size_t values = 0, empties = 0;
    for (std::size_t f = 0; f < 464; ++f) {
        const auto cells = split(lines[1 + f], ',');
        ASSERT_EQ(cells.size(), 121u) << "row " << f;
        double t = -1;
        std::from_chars(cells[0].data(), cells[0].data() + cells[0].size(), t);
        EXPECT_EQ(t, double(f) / 250.0);
        for (std::size_t m = 0; m < 40; ++m)
            for (std::size_t a = 0; a < 3; ++a) {
                const std::string& c = cells[1 + 3 * m + a];
                if (!take.visible(f, m)) {
                    EXPECT_TRUE(c.empty());
                    empties += c.empty();
                    continue;
                }
                double v = NAN;
                const auto r = std::from_chars(c.data(), c.data() + c.size(), v);
                ASSERT_EQ(r.ptr, c.data() + c.size()) << c;
                EXPECT_EQ(v, take.at(f, m)[int(a)]);  // shortest round-trip text: exact
                ++values;
            }
    }
    // Missing marker samples in the file, counted with awk over all 40 markers (the loop of the
    // trc_reader_test.cpp comment, summed): 15005, three empty cells each.
    EXPECT_EQ(empties, 3u * 15005u);
    EXPECT_EQ(values + empties, 464u * 120u);
    EXPECT_EQ(lines[1 + 57].substr(0, 38), "0.228,4.30232861,0.49192059,0.67167871");
}

TEST(WriteMarkerCsv, QuotesNamesThatNeedIt) {
    MarkerTake take({"a,b", "q\"x"}, 100.0, 1);
    take.at(0, 0) = Eigen::Vector3d(0.1, 0.2, 0.3);
    const ScratchDir scratch("write-csv-quote");
    const std::string out = scratch.path + "/q.csv";
    mimic::write_marker_csv(take, out);
    EXPECT_EQ(slurp(out),
              "time,\"a,b_x\",\"a,b_y\",\"a,b_z\",\"q\"\"x_x\",\"q\"\"x_y\",\"q\"\"x_z\"\n"
              "0,0.1,0.2,0.3,,,\n");
}

TEST(MarkerWriters, FailedWritesLeaveNoPartialFile) {
    const ScratchDir scratch("write-fail");
    const std::string dir = scratch.path;
    MarkerTake take({"A", "B"}, 100.0, 2);
    take.at(0, 0) = Eigen::Vector3d(1, 2, 3);

    // Target is a directory: the rename fails, the temporary file goes.
    fs::create_directory(dir + "/out.trc");
    EXPECT_THROW(mimic::write_trc(take, dir + "/out.trc"), FormatError);
    EXPECT_THROW(mimic::write_marker_csv(take, dir + "/out.trc"), FormatError);
    EXPECT_TRUE(fs::is_directory(dir + "/out.trc"));
    EXPECT_TRUE(no_temporary_left(dir));

    // Parent directory missing.
    EXPECT_THROW(mimic::write_trc(take, dir + "/no/such/dir/out.trc"), FormatError);

    // Writes that fail on the content (a name with a tab, bad units, bad precision) leave an
    // existing file as it was.
    const std::string existing = dir + "/keep.trc";
    std::ofstream(existing) << "previous content\n";
    MarkerTake bad({"A\tB"}, 100.0, 1);
    try {
        mimic::write_trc(bad, existing);
        ADD_FAILURE() << "no FormatError";
    } catch (const FormatError& e) {
        EXPECT_NE(std::string(e.what()).find("keep.trc: marker name"), std::string::npos) << e.what();
    }
    EXPECT_THROW(mimic::write_trc(take, existing, {"furlong", 6}), FormatError);
    EXPECT_THROW(mimic::write_trc(take, existing, {"mm", -1}), FormatError);
    EXPECT_THROW(mimic::write_trc(MarkerTake({"A"}, 0.0, 1), existing), FormatError);
    EXPECT_THROW(mimic::write_trc(MarkerTake({}, 100.0, 1), existing), FormatError);
    MarkerTake huge({"A"}, 100.0, 1);
    huge.at(0, 0) = Eigen::Vector3d(1e306, 0, 0);  // finite in metres, infinite in mm
    EXPECT_THROW(mimic::write_trc(huge, existing), FormatError);
    EXPECT_EQ(slurp(existing), "previous content\n");
    EXPECT_TRUE(no_temporary_left(dir));

    // And a good write replaces it whole.
    mimic::write_trc(take, existing);
    const MarkerTake back = mimic::read_trc(existing);
    EXPECT_EQ(back.at(0, 0), Eigen::Vector3d(1, 2, 3));
    EXPECT_FALSE(back.visible(1, 1));
}
