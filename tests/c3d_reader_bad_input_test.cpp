// C3D reader on damaged and unusual input: each problem is either a one-line FormatError that
// names the file and the problem, or (truncation, odd pointers, NaN samples) a take plus a
// provenance warning. Damaged files are made from the real cmu take or from small files of our
// writer, patched at byte offsets found by looking the parameter records up by name.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "formats/c3d_reader.hpp"
#include "formats/c3d_writer.hpp"
#include "formats/format_error.hpp"
#include "tests/test_support.hpp"

namespace mimic {
namespace {

using Bytes = std::vector<std::uint8_t>;
using ::testing::HasSubstr;

Bytes file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The FormatError message of reading `bytes` as `name`, or "" when it reads.
std::string error_of(const Bytes& bytes, const std::string& name) {
    try {
        read_c3d_bytes(bytes, name);
    } catch (const FormatError& e) {
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
        return e.what();
    }
    return "";
}

bool has_warning(const MarkerTake& t, const std::string& text) {
    return std::any_of(t.provenance.warnings.begin(), t.provenance.warnings.end(),
                       [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

// Byte index of the record named `name` (its name-length byte), searching from the parameter
// section (byte 512). Records are: int8 name length, int8 group id, name, int16 offset, ...
std::size_t record(const Bytes& b, const std::string& name, std::size_t from = 512) {
    for (std::size_t i = from; i + 2 + name.size() <= b.size(); ++i)
        if (std::abs(int(std::int8_t(b[i]))) == int(name.size()) && std::memcmp(&b[i + 2], name.data(), name.size()) == 0)
            return i;
    ADD_FAILURE() << "no record " << name;
    return 0;
}
// Byte index of a parameter's data: after name, offset, type, dim count and dims.
std::size_t data_of(const Bytes& b, const std::string& name) {
    const std::size_t r = record(b, name);
    const std::size_t body = r + 2 + name.size() + 2;
    return body + 2 + b[body + 1];
}
void put_u16(Bytes& b, std::size_t at, std::uint16_t v) { b[at] = std::uint8_t(v), b[at + 1] = std::uint8_t(v >> 8); }
void put_f32(Bytes& b, std::size_t at, float v) { std::memcpy(&b[at], &v, 4); }  // Intel order, as the test runs on x86

// A small Intel float file from our writer: 3 markers x 4 frames at 100 Hz, data at block 3.
Bytes small_file(double rate = 100.0) {
    MarkerTake t({"LFHD", "RFHD", "C7"}, rate, 4);
    for (std::size_t f = 0; f < 4; ++f)
        for (std::size_t m = 0; m < 3; ++m) t.at(f, m) = Eigen::Vector3d(0.1 * double(f), 0.2 * double(m), 1.5);
    return encode_c3d(t, {});
}
std::size_t data_start(const Bytes& b) { return (std::size_t(b[16] | b[17] << 8) - 1) * 512; }

TEST(C3dBadInput, EmptyFile) {
    EXPECT_EQ(error_of({}, "empty.c3d"), "empty.c3d: empty file (0 bytes)");
    const std::string dir = test::temp_dir("c3d-empty");
    const std::string path = dir + "/empty.c3d";
    std::ofstream(path).close();
    EXPECT_THROW(
        {
            try {
                read_c3d(path);
            } catch (const FormatError& e) {
                EXPECT_EQ(std::string(e.what()), path + ": empty file (0 bytes)");
                throw;
            }
        },
        FormatError);
    EXPECT_THROW(read_c3d(dir + "/missing.c3d"), FormatError);
}

TEST(C3dBadInput, WrongMagicByte) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    Bytes b = file_bytes(path);
    b[1] = 0x51;
    EXPECT_EQ(error_of(b, "cmu.c3d"), "cmu.c3d: not a C3D file: byte 2 is 0x51, expected 0x50");
    Bytes text(600, 'a');
    EXPECT_EQ(error_of(text, "notes.txt"), "notes.txt: not a C3D file: byte 2 is 0x61, expected 0x50");
}

TEST(C3dBadInput, TruncatedInsideTheData) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    const Bytes full = file_bytes(path);
    const MarkerTake whole = read_c3d_bytes(full, "cmu.c3d");
    // Data at 6144, 656 bytes a frame: cut 100 bytes into frame 1201.
    const Bytes cut(full.begin(), full.begin() + 6144 + 1200 * 656 + 100);
    const MarkerTake t = read_c3d_bytes(cut, "cut.c3d");
    EXPECT_EQ(t.frame_count(), 1200u);
    EXPECT_TRUE(has_warning(t, "file ends after 1200 of 1854 frames"));
    EXPECT_EQ(t.at(1199, 33), whole.at(1199, 33));
    // Cut before the first complete frame: nothing to read.
    const Bytes first(full.begin(), full.begin() + 6144 + 600);
    EXPECT_EQ(error_of(first, "cut.c3d"),
              "cut.c3d: no complete frame: the file ends before frame 1 of 1854 (656 bytes a frame from byte 6144)");
}

TEST(C3dBadInput, TruncatedInsideTheHeaderOrParameters) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    const Bytes full = file_bytes(path);
    EXPECT_EQ(error_of(Bytes(full.begin(), full.begin() + 300), "cut.c3d"),
              "cut.c3d: too short for a C3D header (300 bytes, need 512)");
    // The parameter section header (byte 512) says 11 blocks: bytes 512..6143.
    EXPECT_EQ(error_of(Bytes(full.begin(), full.begin() + 3000), "cut.c3d"),
              "cut.c3d: parameter section (11 blocks from block 2) runs past the end of the file (3000 bytes)");
}

TEST(C3dBadInput, ParameterPointerOddities) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    const Bytes full = file_bytes(path);
    for (std::uint8_t pointer : {0, 1, 200}) {
        Bytes b = full;
        b[0] = pointer;
        const MarkerTake t = read_c3d_bytes(b, "odd.c3d");
        EXPECT_EQ(t.frame_count(), 1854u);
        EXPECT_TRUE(has_warning(t, "header points to parameter block " + std::to_string(pointer) + "; parameters found at block 2"));
    }
    Bytes b = small_file();  // 1 header + 1 parameter block + 192 data bytes: 3 blocks
    b[0] = 250;
    b[512 + 3] = 0;  // and no parameter header at block 2 either
    EXPECT_EQ(error_of(b, "odd.c3d"), "odd.c3d: parameter section points past the end of the file (block 250 of 3)");
    b = full;
    b[512 + 3] = 99;
    EXPECT_EQ(error_of(b, "odd.c3d"),
              "odd.c3d: unknown processor type 99 in the parameter section header (expected 84 Intel, 85 DEC or 86 MIPS)");
}

TEST(C3dBadInput, FileStartingWithZeroBlocks) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    const Bytes full = file_bytes(path);
    Bytes b(1024, 0);
    b.insert(b.end(), full.begin(), full.end());
    const MarkerTake t = read_c3d_bytes(b, "padded.c3d");
    const MarkerTake ref = read_c3d_bytes(full, "cmu.c3d");
    EXPECT_EQ(t.frame_count(), 1854u);
    EXPECT_EQ(t.at(1000, 33), ref.at(1000, 33));
    EXPECT_TRUE(has_warning(t, "file begins with 1024 zero bytes"));
    EXPECT_EQ(error_of(Bytes(4096, 0), "zeros.c3d"), "zeros.c3d: not a C3D file: byte 2 is 0x00, expected 0x50");
}

TEST(C3dBadInput, AbsurdCountsAreCappedByTheFileSize) {
    Bytes b = small_file();
    // POINT:FRAMES = 65535 sends the reader to TRIAL, whose end field says frame 10^9
    // (0x3B9ACA00: low word 0xCA00, high word 0x3B9A).
    put_u16(b, data_of(b, "FRAMES"), 65535);
    const std::size_t end_field = data_of(b, "ACTUAL_END_FIELD");
    put_u16(b, end_field, 0xCA00);
    put_u16(b, end_field + 2, 0x3B9A);
    const MarkerTake t = read_c3d_bytes(b, "absurd.c3d");
    EXPECT_EQ(t.frame_count(), 4u);
    EXPECT_TRUE(has_warning(t, "file ends after 4 of 1000000000 frames"));
    // 60000 points (header word 2 and POINT:USED): a frame would be 960000 bytes, more than the file.
    put_u16(b, 2, 60000);
    put_u16(b, data_of(b, "USED"), 60000);
    EXPECT_THAT(error_of(b, "absurd.c3d"), HasSubstr("absurd.c3d: no complete frame: the file ends before frame 1 of 1000000000"));
}

TEST(C3dBadInput, ZeroPointFramesFallsBackToTrial) {
    Bytes b = small_file();
    put_u16(b, data_of(b, "FRAMES"), 0);  // a writer that never filled it in; TRIAL says 1..4
    const MarkerTake t = read_c3d_bytes(b, "zero-frames.c3d");
    EXPECT_EQ(t.frame_count(), 4u);
    EXPECT_EQ(t.provenance.metadata.at("frame_count_source"), "TRIAL");
}

TEST(C3dBadInput, NonFiniteSamplesBecomeMissing) {
    Bytes b = small_file();
    const std::size_t d = data_start(b);  // frame f, point i at d + f * 48 + i * 16
    put_f32(b, d + 0, std::nanf(""));                                   // frame 0 LFHD x
    put_f32(b, d + 2 * 48 + 1 * 16 + 4, std::numeric_limits<float>::infinity());  // frame 2 RFHD y
    put_f32(b, d + 3 * 48 + 2 * 16 + 12, std::nanf(""));                // frame 3 C7 residual
    const MarkerTake t = read_c3d_bytes(b, "nan.c3d");
    EXPECT_FALSE(t.visible(0, 0));
    EXPECT_FALSE(t.visible(2, 1));
    EXPECT_FALSE(t.visible(3, 2));
    EXPECT_TRUE(t.visible(1, 0));
    EXPECT_EQ(gap_stats(t, 0).missing_frames + gap_stats(t, 1).missing_frames + gap_stats(t, 2).missing_frames, 3u);
    EXPECT_TRUE(has_warning(t, "2 samples with non-finite coordinates marked missing"));
    // Listed for cleaning and inspect (a NaN residual is the file's own "missing", not listed).
    ASSERT_EQ(t.non_finite.size(), 2u);
    EXPECT_EQ(t.non_finite[0].frame, 0u);
    EXPECT_EQ(t.non_finite[0].marker, 0u);
    EXPECT_EQ(t.non_finite[1].frame, 2u);
    EXPECT_EQ(t.non_finite[1].marker, 1u);
    EXPECT_EQ(t.at(1, 2), Eigen::Vector3d(double(float(100.0)) * 0.001, double(float(400.0)) * 0.001, double(float(1500.0)) * 0.001));
}

TEST(C3dBadInput, NonFiniteRateOrScaleIsAnError) {
    Bytes b = small_file();
    put_f32(b, data_of(b, "RATE"), std::nanf(""));
    EXPECT_EQ(error_of(b, "nan.c3d"), "nan.c3d: frame rate nan Hz is not a positive number");
    b = small_file();
    put_f32(b, data_of(b, "SCALE"), 0.0f);
    EXPECT_EQ(error_of(b, "zero.c3d"), "zero.c3d: POINT:SCALE is 0.000000 (must be a non-zero number)");
}

TEST(C3dBadInput, LabelLessFileAndMissingPointGroup) {
    Bytes b = small_file();
    const std::size_t labels = record(b, "LABELS");
    b[labels + 2 + 5] = 'X';  // LABELS -> LABELX
    EXPECT_EQ(error_of(b, "nolabels.c3d"), "nolabels.c3d: no point labels (POINT:LABELS is missing or empty)");
    b = small_file();
    const std::size_t at = data_of(b, "LABELS");
    std::fill(b.begin() + std::ptrdiff_t(at), b.begin() + std::ptrdiff_t(at + 3 * 4), std::uint8_t(' '));
    EXPECT_EQ(error_of(b, "blank.c3d"), "blank.c3d: no point labels (POINT:LABELS is missing or empty)");
    b = small_file();
    b[record(b, "POINT") + 2] = 'Q';
    EXPECT_EQ(error_of(b, "nopoint.c3d"), "nopoint.c3d: no POINT group in the parameter section");
}

TEST(C3dBadInput, LockedParametersAndSignedNameLengths) {
    Bytes b = small_file(250.0);
    const std::size_t rate = record(b, "RATE");
    b[rate] = std::uint8_t(std::int8_t(-4));  // a locked parameter: negative name length
    const MarkerTake t = read_c3d_bytes(b, "locked.c3d");
    EXPECT_EQ(t.rate_hz(), 250.0);
    EXPECT_EQ(t.marker_count(), 3u);
}

TEST(C3dBadInput, BackwardParameterOffsetEndsTheChain) {
    // UNITS precedes LABELS; an offset of -2 (0xFFFE) would point back into UNITS itself. Read as
    // 65534 it points past the section: the chain ends there (no loop), LABELS is never reached.
    Bytes b = small_file();
    const std::size_t units = record(b, "UNITS");
    put_u16(b, units + 2 + 5, 0xFFFE);
    EXPECT_EQ(error_of(b, "loop.c3d"), "loop.c3d: no point labels (POINT:LABELS is missing or empty)");
}

TEST(C3dBadInput, CortexLabelsInDescriptionsAndOcclusionValue) {
    MarkerTake t({"M001", "M002", "Marker3"}, 60.0, 2);
    t.descriptions = {"LFHD", "RFHD", "a long description"};
    for (std::size_t f = 0; f < 2; ++f)
        for (std::size_t m = 0; m < 3; ++m) t.at(f, m) = Eigen::Vector3d(0.5, 0.25, 1.0);
    t.at(1, 0) = Eigen::Vector3d(9999.999, 9999.999, 9999.999);  // 9999999 mm: Cortex's "occluded"
    const MarkerTake back = read_c3d_bytes(encode_c3d(t, {}), "cortex.c3d");
    EXPECT_EQ(back.names(), (std::vector<std::string>{"LFHD", "RFHD", "Marker3"}));
    EXPECT_EQ(back.provenance.metadata.at("labels_source"), "POINT:DESCRIPTIONS");
    EXPECT_FALSE(back.visible(1, 0));
    EXPECT_TRUE(back.visible(0, 0));
    EXPECT_TRUE(has_warning(back, "1 samples with Cortex's 9999999 marked missing"));
}

TEST(C3dBadInput, SeveralSubjectPrefixesAreKept) {
    MarkerTake t({"Anna:LFHD", "Ben:LFHD"}, 60.0, 1);
    t.at(0, 0) = t.at(0, 1) = Eigen::Vector3d(0, 0, 1);
    const MarkerTake back = read_c3d_bytes(encode_c3d(t, {}), "two.c3d");
    EXPECT_EQ(back.names(), t.names());
    EXPECT_TRUE(back.subject.empty());
    EXPECT_TRUE(has_warning(back, "several subject prefixes (Anna:, Ben:)"));
}

TEST(C3dBadInput, FrameCountAbove32767IsUnsigned) {
    MarkerTake t({"A"}, 100.0, 40000);  // POINT:FRAMES int16 bits 0x9C40 = -25536 as signed
    for (std::size_t f = 0; f < 40000; ++f) t.at(f, 0) = Eigen::Vector3d(0, 0, 1);
    const MarkerTake back = read_c3d_bytes(encode_c3d(t, {}), "long.c3d");
    EXPECT_EQ(back.frame_count(), 40000u);
    EXPECT_EQ(back.provenance.metadata.at("frame_count_source"), "POINT:FRAMES");
}

}  // namespace
}  // namespace mimic
