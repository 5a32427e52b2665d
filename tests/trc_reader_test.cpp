// TRC reader on the two OpenSim files of ../shared/data/mocap, on variants of their text built
// here (CRLF, spaces, NaN, units, blank line, key order), and on broken input.
//
// Expected values were read from the files independently of mimic, with awk on the tab-separated
// fields (awk field k = cell k, line numbers as `sed -n Np` counts them), e.g.
//   awk -F'\t' 'NR==7{print $1,$2,$3,$4,$5}' opensim_subject01_walk1.trc
// Missing-sample counts per marker m (blanks file, data from line 7):
//   awk -F'\t' 'NR>6{for(m=0;m<40;m++){miss=0;for(a=0;a<3;a++){g=$(3+3*m+a);gsub(/[ \r]/,"",g);
//                if(g=="")miss=1} if(miss)c[m]++}} END{for(m=0;m<40;m++)print m,c[m]+0}'
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "formats/format_error.hpp"
#include "formats/trc_reader.hpp"
#include "test_support.hpp"

using mimic::FormatError;
using mimic::MarkerTake;
using mimic::parse_trc;

namespace {

using mimic::test::slurp;

std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
    std::string out;
    for (const auto& l : lines) out += l + "\n";
    return out;
}

std::vector<std::string> split_tabs(const std::string& line) {
    std::vector<std::string> cells;
    std::size_t start = 0;
    while (true) {
        const auto tab = line.find('\t', start);
        cells.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
        if (tab == std::string::npos) return cells;
        start = tab + 1;
    }
}

std::string join_tabs(const std::vector<std::string>& cells) {
    std::string out;
    for (std::size_t i = 0; i < cells.size(); ++i) out += (i ? "\t" : "") + cells[i];
    return out;
}

// Every data cell (line 7 on) that is empty or blank replaced by `token`.
std::string fill_missing(const std::string& text, const std::string& token) {
    auto lines = split_lines(text);
    for (std::size_t i = 6; i < lines.size(); ++i) {
        auto cells = split_tabs(lines[i]);
        for (auto& c : cells)
            if (c.find_first_not_of(" \r") == std::string::npos) c = token;
        lines[i] = join_tabs(cells);
    }
    return join_lines(lines);
}

// Runs of tabs (and a trailing tab) become single spaces, as a space-separated exporter writes.
std::string tabs_to_spaces(const std::string& text) {
    std::string out;
    for (char c : text) {
        if (c == '\t') {
            if (out.empty() || out.back() != ' ') out += ' ';
        } else {
            out += c;
        }
    }
    return out;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t p = 0; (p = s.find(from, p)) != std::string::npos; p += to.size()) s.replace(p, from.size(), to);
    return s;
}

std::size_t missing_frames(const MarkerTake& take, const std::string& marker) {
    const int m = take.find(marker);
    EXPECT_GE(m, 0) << marker;
    return m < 0 ? 0 : mimic::gap_stats(take, std::size_t(m)).missing_frames;
}

// Same names, rate, frames, numbering; positions equal within `tol` (in metres), NaN where NaN.
void expect_same_take(const MarkerTake& a, const MarkerTake& b, double tol = 0.0) {
    ASSERT_EQ(a.names(), b.names());
    EXPECT_EQ(a.rate_hz(), b.rate_hz());
    ASSERT_EQ(a.frame_count(), b.frame_count());
    EXPECT_EQ(a.first_frame, b.first_frame);
    std::size_t differing = 0;
    for (std::size_t i = 0; i < a.positions().size(); ++i) {
        const double x = a.positions()[i], y = b.positions()[i];
        const bool same = (std::isnan(x) && std::isnan(y)) || std::abs(x - y) <= tol;
        differing += !same;
    }
    EXPECT_EQ(differing, 0u);
}

void expect_error(const std::string& text, const std::string& fragment) {
    try {
        parse_trc(text, "take.trc");
        ADD_FAILURE() << "no FormatError; expected one containing \"" << fragment << "\"";
    } catch (const FormatError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind("take.trc: ", 0), 0u) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
        EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
    }
}

// The file's millimetres as the reader converts them (value times 1e-3, one rounding), so the
// comparison can be exact.
Eigen::Vector3d mm(double x, double y, double z) { return Eigen::Vector3d(x * 1e-3, y * 1e-3, z * 1e-3); }

const char* const walk1 = "mocap/opensim_subject01_walk1.trc";
const char* const blanks = "mocap/opensim_blanks_for_missing.trc";

}  // namespace

TEST(TrcReader, OpenSimWalkHeaderAndValues) {
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file(walk1));
    const MarkerTake take = mimic::read_trc(path);
    EXPECT_EQ(take.frame_count(), 151u);
    EXPECT_EQ(take.marker_count(), 41u);
    EXPECT_EQ(take.rate_hz(), 60.0);
    EXPECT_EQ(take.first_frame, 1u);
    EXPECT_EQ(take.names().front(), "R.ASIS");  // line 4, field 3
    EXPECT_EQ(take.names().back(), "Top.Head");  // line 4, field NF-3
    EXPECT_EQ(take.provenance.format, "trc");
    EXPECT_EQ(take.provenance.source_units, "mm");
    EXPECT_EQ(take.provenance.to_metres, 1e-3);
    EXPECT_EQ(take.provenance.metadata.at("PathFileType"), "4");
    EXPECT_EQ(take.provenance.metadata.at("PathFileType.axes"), "(X/Y/Z)");
    EXPECT_EQ(take.provenance.metadata.at("PathFileType.name"), "subject01_walk1.trc");
    EXPECT_EQ(take.provenance.metadata.at("CameraRate"), "60.00");
    EXPECT_EQ(take.provenance.metadata.at("OrigNumFrames"), "151");  // written "       151"
    EXPECT_TRUE(take.provenance.warnings.empty());
    // line 7 (frame 1), fields 3-5: R.ASIS
    EXPECT_EQ(take.at(0, 0), mm(617.247620, 1055.275020, 170.781980));
    // line 82 (frame 76), fields 123-125: Top.Head
    EXPECT_EQ(take.at(75, 40), mm(716.997620, 1751.473390, 51.178550));
    // line 157 (frame 151), fields 3-5
    EXPECT_EQ(take.at(150, 0), mm(597.613650, 1045.068850, 169.864320));
    // awk counts no empty or NaN data cell in this file.
    for (std::size_t m = 0; m < take.marker_count(); ++m) EXPECT_EQ(mimic::gap_stats(take, m).missing_frames, 0u);
}

TEST(TrcReader, OpenSimBlanksAreMissingSamples) {
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file(blanks));
    const MarkerTake take = mimic::read_trc(path);
    EXPECT_EQ(take.frame_count(), 464u);
    EXPECT_EQ(take.marker_count(), 40u);
    EXPECT_EQ(take.rate_hz(), 250.0);
    EXPECT_EQ(take.names().front(), "LTH3");
    EXPECT_EQ(take.names().back(), "RKJC");
    EXPECT_EQ(take.provenance.metadata.at("OrigNumFrames"), "1103");
    EXPECT_EQ(take.provenance.metadata.at("OrigDataStartFrame"), "1");
    EXPECT_TRUE(take.provenance.warnings.empty());
    // awk counts (see the file comment): marker index: missing frames
    EXPECT_EQ(missing_frames(take, "LTH3"), 57u);   // 0
    EXPECT_EQ(missing_frames(take, "T10"), 99u);    // 1
    EXPECT_EQ(missing_frames(take, "LTB2"), 135u);  // 2
    EXPECT_EQ(missing_frames(take, "RCAL"), 317u);  // 10
    EXPECT_EQ(missing_frames(take, "LASI"), 451u);  // 24
    EXPECT_EQ(missing_frames(take, "RKJC"), 463u);  // 39
    // line 7 (frame 1) holds no value at all; LTH3 first appears on line 64 (frame 58)
    for (std::size_t m = 0; m < 40; ++m) EXPECT_FALSE(take.visible(0, m));
    EXPECT_FALSE(take.visible(56, 0));
    EXPECT_EQ(take.at(57, 0), mm(4302.32861, 491.92059, 671.67871));
    // line 200 (frame 194), fields 3-5
    EXPECT_EQ(take.at(193, 0), mm(3283.12646, 451.81073, 683.03571));
    // line 470 (frame 464, the last line, without a final newline): RKJC's only sample, fields 120-122
    EXPECT_EQ(take.at(463, 39), mm(1770.61169, 599.12988, 500.95572));
}

TEST(TrcReader, TextVariantsGiveTheSameTake) {
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file(walk1));
    const std::string text = slurp(path);
    const MarkerTake ref = parse_trc(text, "walk1.trc");

    SCOPED_TRACE("CRLF");
    expect_same_take(ref, parse_trc(replace_all(text, "\n", "\r\n"), "crlf.trc"));
    SCOPED_TRACE("spaces");
    const std::string spaced = tabs_to_spaces(text);
    ASSERT_EQ(spaced.find('\t'), std::string::npos);
    expect_same_take(ref, parse_trc(spaced, "spaces.trc"));
    SCOPED_TRACE("spaces + CRLF");
    expect_same_take(ref, parse_trc(replace_all(spaced, "\n", "\r\n"), "spaces_crlf.trc"));

    auto lines = split_lines(text);
    ASSERT_TRUE(lines[5].empty());
    SCOPED_TRACE("no blank line");
    auto no_blank = lines;
    no_blank.erase(no_blank.begin() + 5);
    expect_same_take(ref, parse_trc(join_lines(no_blank), "noblank.trc"));
    SCOPED_TRACE("two blank lines and padding");
    auto padded = lines;
    padded.insert(padded.begin() + 5, "  \t ");
    padded[7] += "   ";  // the first row
    expect_same_take(ref, parse_trc(join_lines(padded), "padded.trc"));

    SCOPED_TRACE("keys reordered");
    auto reordered = lines;
    auto keys = split_tabs(lines[1]), values = split_tabs(lines[2]);
    std::reverse(keys.begin(), keys.end());
    std::reverse(values.begin(), values.end());
    reordered[1] = join_tabs(keys);
    reordered[2] = join_tabs(values);
    const MarkerTake r = parse_trc(join_lines(reordered), "reordered.trc");
    expect_same_take(ref, r);
    EXPECT_EQ(r.provenance.metadata.at("Units"), "mm");
}

TEST(TrcReader, NaNSpellingsAndSpacesForMissing) {
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file(blanks));
    const std::string text = slurp(path);
    const MarkerTake ref = parse_trc(text, "blanks.trc");
    for (const char* token : {"NaN", "nan", "NAN", "-nan"}) {
        SCOPED_TRACE(token);
        const std::string with_nan = fill_missing(text, token);
        ASSERT_NE(with_nan.find(std::string("\t") + token + "\t"), std::string::npos);
        expect_same_take(ref, parse_trc(with_nan, "nan.trc"));
        // With every missing cell spelled out, the file survives the loss of its tabs.
        expect_same_take(ref, parse_trc(tabs_to_spaces(with_nan), "nan_spaces.trc"));
    }
}

TEST(TrcReader, UnitsAreConvertedToMetres) {
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file(walk1));
    const std::string text = slurp(path);
    auto lines = split_lines(text);
    const MarkerTake ref = parse_trc(text, "mm.trc");
    struct Case { const char* units; double scale; };  // metres per file unit / metres per mm
    for (Case c : {Case{"cm", 10.0}, Case{"m", 1000.0}, Case{"meters", 1000.0}, Case{"millimeters", 1.0},
                   Case{"CM", 10.0}}) {
        SCOPED_TRACE(c.units);
        auto l = lines;
        l[2] = replace_all(l[2], "\tmm\t", std::string("\t") + c.units + "\t");
        const MarkerTake take = parse_trc(join_lines(l), "units.trc");
        EXPECT_EQ(take.provenance.source_units, c.units);
        ASSERT_EQ(take.frame_count(), ref.frame_count());
        double worst = 0.0;
        for (std::size_t i = 0; i < ref.positions().size(); ++i)
            worst = std::max(worst, std::abs(take.positions()[i] - c.scale * ref.positions()[i]) /
                                        std::max(1.0, std::abs(take.positions()[i])));
        EXPECT_LT(worst, 1e-15);
    }
}

TEST(TrcReader, ShortFilesAndShortRows) {
    MIMIC_REQUIRE_FILE(path, mimic::test::data_file(walk1));
    const auto lines = split_lines(slurp(path));
    ASSERT_EQ(lines.size(), 157u);

    // 20 rows fewer than NumFrames: read what is there, say so.
    const MarkerTake cut = parse_trc(join_lines({lines.begin(), lines.end() - 20}), "cut.trc");
    EXPECT_EQ(cut.frame_count(), 131u);
    ASSERT_EQ(cut.provenance.warnings.size(), 1u);
    EXPECT_NE(cut.provenance.warnings[0].find("NumFrames is 151 but the file holds 131 rows"), std::string::npos);

    // The file ends in the middle of its last row: that row is dropped with a warning.
    const auto last = split_tabs(lines.back());
    const std::string torn = join_lines({lines.begin(), lines.end() - 1}) + join_tabs({last.begin(), last.begin() + 4});
    const MarkerTake t = parse_trc(torn, "torn.trc");
    EXPECT_EQ(t.frame_count(), 150u);
    EXPECT_EQ(t.provenance.warnings.size(), 2u);

    // A row that stops on a marker boundary: the absent markers are missing.
    auto l = lines;
    const auto cells = split_tabs(l[6]);
    l[6] = join_tabs({cells.begin(), cells.begin() + 5});  // frame, time, R.ASIS x y z
    const MarkerTake s = parse_trc(join_lines(l), "short.trc");
    EXPECT_TRUE(s.visible(0, 0));
    for (std::size_t m = 1; m < 41; ++m) EXPECT_FALSE(s.visible(0, m));
    EXPECT_TRUE(s.visible(1, 40));

    // A row that stops inside a marker, in the middle of the file: an error naming the line.
    l = lines;
    l[6] = join_tabs({cells.begin(), cells.begin() + 3});
    expect_error(join_lines(l), "line 7: expected 125 values, found 3");
    // One value too many.
    l = lines;
    l[8] += "1.0";
    expect_error(join_lines(l), "line 9: expected 125 values, found 126");
}

// A MotionAnalysis (Cortex/EVaRT) export as those tools write it: Windows path with spaces on
// line 1, CRLF, frames numbered from OrigDataStartFrame, a trailing tab on every line.
TEST(TrcReader, MotionAnalysisVariant) {
    const std::string text =
        "PathFileType\t4\t(X/Y/Z)\tC:\\Capture Data\\walk 01.trc\t\r\n"
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\t\r\n"
        "120.00\t120.00\t3\t2\tmm\t120.00\t120\t3000\t\r\n"
        "Frame#\tTime\tSubject:LFHD\t\t\tSubject:RFHD\t\t\t\r\n"
        "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\t\r\n"
        "\r\n"
        "120\t0.99167\t10.5\t20.25\t1500.0\t\t\t\t\r\n"
        "121\t1.00000\t10.6\t20.3\t1500.5\t-10.5\t20.25\t1500.0\t\r\n"
        "122\t1.00833\t10.7\t20.35\t1501.0\t-10.6\t20.3\t1500.5\t\r\n";
    const MarkerTake take = parse_trc(text, "ma.trc");
    EXPECT_EQ(take.provenance.metadata.at("PathFileType.name"), "C:\\Capture Data\\walk 01.trc");
    EXPECT_EQ(take.provenance.metadata.at("OrigDataStartFrame"), "120");
    EXPECT_EQ(take.first_frame, 120u);
    EXPECT_EQ(take.rate_hz(), 120.0);
    EXPECT_EQ(take.names(), (std::vector<std::string>{"Subject:LFHD", "Subject:RFHD"}));
    EXPECT_FALSE(take.visible(0, 1));
    EXPECT_EQ(take.at(2, 1), mm(-10.6, 20.3, 1500.5));
    EXPECT_TRUE(take.provenance.warnings.empty());
}

TEST(TrcReader, FilesThatCannotBeRead) {
    const std::string dir = mimic::test::temp_dir("trc-read");
    for (const std::string& path : {dir + "/absent.trc", dir}) {
        try {
            mimic::read_trc(path);
            ADD_FAILURE() << path;
        } catch (const FormatError& e) {
            EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
        }
    }
    std::filesystem::remove_all(dir);
}

TEST(TrcReader, FrameNumbersAreKept) {
    const std::string text =
        "PathFileType\t4\t(X/Y/Z)\tx.trc\n"
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n"
        "100\t100\t2\t1\tm\n"
        "Frame#\tTime\tA\t\t\t\n"
        "\t\tX1\tY1\tZ1\n"
        "\n"
        "41\t0.40\t1\t2\t3\n"
        "42\t0.41\t4\t5\t6\n";
    const MarkerTake take = parse_trc(text, "x.trc");
    EXPECT_EQ(take.first_frame, 41u);
    EXPECT_EQ(take.rate_hz(), 100.0);
    EXPECT_EQ(take.at(1, 0), Eigen::Vector3d(4, 5, 6));
    // The rate comes from DataRate, not from the time column.
    const MarkerTake odd = parse_trc(replace_all(text, "100\t100", "120\t100"), "x.trc");
    EXPECT_EQ(odd.rate_hz(), 120.0);
}

TEST(TrcReader, BrokenInputIsOneLineFormatError) {
    const std::string good =
        "PathFileType\t4\t(X/Y/Z)\tx.trc\n"
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n"
        "100\t100\t2\t1\tmm\n"
        "Frame#\tTime\tA\t\t\n"
        "\t\tX1\tY1\tZ1\n"
        "\n"
        "1\t0.00\t1\t2\t3\n"
        "2\t0.01\t4\t5\t6\n";
    ASSERT_EQ(parse_trc(good, "take.trc").frame_count(), 2u);

    expect_error("", "empty file");
    expect_error(good.substr(0, good.find("100\t100")), "line 3: file ends inside the header");
    expect_error(good.substr(0, good.find("Frame#")), "line 4: file ends inside the header");
    expect_error(good.substr(0, good.find("\n\n") + 2), "no data rows");
    expect_error(replace_all(good, "PathFileType", "PathFile"), "line 1: not a TRC file");
    expect_error("<?xml version=\"1.0\"?>\n<OpenSimDocument/>\n", "line 1: not a TRC file");
    expect_error(std::string("\x00\x01\x02\xff\n\x7f\x10", 7), "line 1: not a TRC file");
    expect_error(replace_all(good, "2\t1\tmm", "2\t999999999\tmm"), "line 4: header NumMarkers is 999999999");
    expect_error(replace_all(good, "2\t1\tmm", "2\t-1\tmm"), "line 3: NumMarkers '-1'");
    expect_error(replace_all(good, "2\t1\tmm", "1000000000000\t1\tmm"), "line 3: NumFrames 1000000000000 is absurd");
    expect_error(replace_all(good, "2\t1\tmm", "99999999999999999999999\t1\tmm"), "line 3: NumFrames");
    expect_error(replace_all(good, "100\t100", "NaN\t100"), "line 3: DataRate 'NaN' is not a sampling rate");
    expect_error(replace_all(good, "100\t100", "0\t100"), "line 3: DataRate '0'");
    expect_error(replace_all(good, "\tmm\n", "\tfeet\n"), "line 3: unknown Units 'feet'");
    expect_error(replace_all(good, "\tmm\n", "\t\n"), "line 3: no Units");
    expect_error(replace_all(good, "2\t0.01", "nan\t0.01"), "line 8: frame number 'nan'");
    {
        // An infinity is a damaged sample, not a broken file: missing, and listed for cleaning
        // and inspect (src/capture/sample_check.hpp).
        const MarkerTake inf = parse_trc(replace_all(good, "0.01\t4", "0.01\tinf"), "inf.trc");
        ASSERT_EQ(inf.non_finite.size(), 1u);
        EXPECT_EQ(inf.non_finite[0].marker, 0u);
        EXPECT_EQ(inf.non_finite[0].frame, 1u);
        EXPECT_FALSE(inf.visible(1, 0));
        EXPECT_TRUE(inf.visible(0, 0));
    }
    expect_error(replace_all(good, "0.01\t4", "0.01\t4,5"), "line 8: value '4,5'");
    expect_error(replace_all(good, "\tA\t", "\t\t"), "line 4: no marker names");
    expect_error(replace_all(good, "Frame#", "Bogus#"), "line 4: expected 'Frame#'");

    // A NaN-laden file is read: every sample is missing, nothing is invented.
    const MarkerTake all_nan = parse_trc(replace_all(replace_all(good, "1\t2\t3", "NaN\tNaN\tNaN"), "4\t5\t6",
                                                     "nan\tnan\tnan"), "take.trc");
    EXPECT_FALSE(all_nan.visible(0, 0));
    EXPECT_FALSE(all_nan.visible(1, 0));

    // A large but sane NumFrames is taken as a claim, not an allocation size.
    const MarkerTake claimed = parse_trc(replace_all(good, "2\t1\tmm", "99999999\t1\tmm"), "take.trc");
    EXPECT_EQ(claimed.frame_count(), 2u);
    EXPECT_EQ(claimed.provenance.warnings.size(), 1u);
}

TEST(TrcReader, MemoryFollowsTheTextNotTheHeader) {
    // 20000 names and 100000 rows of "frame time": 2 billion missing values claimed by 1.3 MB.
    std::string text = "PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tNumMarkers\tUnits\n100\t20000\tmm\nFrame#\tTime";
    for (int i = 0; i < 20000; ++i) text += "\tM" + std::to_string(i) + "\t\t";
    text += "\n";
    for (int i = 1; i <= 100000; ++i) text += std::to_string(i) + "\t0\n";
    expect_error(text, "rows of 20000 markers cannot come from");
}
