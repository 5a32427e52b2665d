// C3D writer: round trips through our reader, and the DEC / MIPS encodings of a known Intel take.
// The three processor types must read back to bitwise equal positions: the Intel file's float32
// values are exactly representable in DEC F_floating and MIPS (big-endian IEEE).
#include <cmath>
#include <cstring>
#include <filesystem>
#include <tuple>

#include <gtest/gtest.h>

#include "formats/c3d_reader.hpp"
#include "formats/c3d_writer.hpp"
#include "formats/format_error.hpp"
#include "tests/test_support.hpp"

namespace mimic {
namespace {

using c3d::Processor;

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Bitwise equal except for the sign of zero: DEC F_floating has no -0 (sign 1 with exponent 0 is
// its "reserved operand"), so a -0.0 written as DEC reads back as +0.0. The analog and computed
// channels of the Plug-in Gait take hold some -0.0 values.
bool bitwise_equal_but_zero_sign(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0 && !(a[i] == 0.0 && b[i] == 0.0)) return false;
    return true;
}

MarkerTake reencode(const MarkerTake& take, Processor p, C3dStorage s = C3dStorage::float32, double scale = 0.1) {
    C3dWriteOptions o;
    o.processor = p;
    o.storage = s;
    o.scale = scale;
    return read_c3d_bytes(encode_c3d(take, o), "reencoded.c3d");
}

// A small synthetic take: `markers` markers on lines, marker 1 missing in frame 1.
MarkerTake synthetic(std::size_t markers, std::size_t frames, double rate = 100.0) {
    std::vector<std::string> names;
    for (std::size_t m = 0; m < markers; ++m) names.push_back("MK" + std::to_string(m));
    MarkerTake t(names, rate, frames);
    for (std::size_t f = 0; f < frames; ++f)
        for (std::size_t m = 0; m < markers; ++m) t.at(f, m) = Eigen::Vector3d(0.001 * double(f), 0.01 * double(m), 1.0);
    if (markers > 1 && frames > 1) t.set_missing(1, 1);
    return t;
}

TEST(C3dWriter, DecAndMipsReadBitwiseEqualToIntel) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    const MarkerTake intel = read_c3d(path);
    for (Processor p : {Processor::intel, Processor::dec, Processor::mips}) {
        const MarkerTake t = reencode(intel, p);
        SCOPED_TRACE(c3d::processor_name(p));
        EXPECT_EQ(t.provenance.processor, c3d::processor_name(p));
        EXPECT_EQ(t.provenance.storage, "float");
        EXPECT_EQ(t.names(), intel.names());
        EXPECT_EQ(t.subject, "TakeoMonday");
        EXPECT_EQ(t.frame_count(), 1854u);
        EXPECT_EQ(t.rate_hz(), 120.0);
        EXPECT_EQ(t.descriptions, intel.descriptions);
        EXPECT_TRUE(bitwise_equal(t.positions(), intel.positions()));
        EXPECT_EQ(gap_stats(t, 40).missing_frames, 3u);  // RSHN's three missing frames survive
        // The CMU lab's 550 fills (residual 0 in the original) are written with residual 0 again,
        // the measured samples with a positive one, so they read back as the same fills.
        std::size_t filled = 0, same = 0;
        for (std::size_t f = 0; f < t.frame_count(); ++f)
            for (std::size_t m = 0; m < t.marker_count(); ++m) {
                filled += t.filled(f, m);
                same += t.filled(f, m) == intel.filled(f, m);
            }
        EXPECT_EQ(filled, 550u);
        EXPECT_EQ(same, t.frame_count() * t.marker_count());
        EXPECT_EQ(t.provenance.warnings, intel.provenance.warnings);
    }
}

// The CMU file's own residuals and camera masks come back from a written copy: exactly at the
// file's own step (0.05 mm, CMU's |POINT:SCALE|), within half a step at the default 0.1 mm (int16
// storage, whose positions need a 0.1 mm step to reach CMU's 1.66 m); the lab's fills carry none
// (residual 0) and stay fills.
TEST(C3dWriter, CarriesTheFilesResidualsAndCameraMasks) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    const MarkerTake intel = read_c3d(path);
    ASSERT_TRUE(intel.has_residuals());
    // Frame 1 of RBWT: residual word 3994 = 0x0F9A, cameras 1-4 (mask 0x0F), 154 steps of 0.05 mm.
    EXPECT_EQ(intel.camera_masks[0], 0x0F);
    EXPECT_NEAR(intel.residuals[0], 154 * 0.05e-3, 1e-9);
    for (const auto& [storage, scale, tolerance] :
         {std::tuple{C3dStorage::float32, 0.05, 1e-9}, std::tuple{C3dStorage::int16, 0.1, 0.05e-3 + 1e-9}}) {
        SCOPED_TRACE(storage == C3dStorage::int16 ? "int16 at 0.1 mm" : "float at 0.05 mm");
        const MarkerTake back = reencode(intel, Processor::intel, storage, scale);
        ASSERT_TRUE(back.has_residuals());
        std::size_t measured = 0, carried = 0;
        for (std::size_t k = 0; k < intel.residuals.size(); ++k) {
            const std::size_t f = k / intel.marker_count(), m = k % intel.marker_count();
            EXPECT_EQ(back.filled(f, m), intel.filled(f, m));
            if (!intel.visible(f, m) || intel.filled(f, m)) {
                EXPECT_TRUE(std::isnan(back.residuals[k]));
                continue;
            }
            ++measured;
            ASSERT_TRUE(std::isfinite(intel.residuals[k]));
            carried += std::fabs(back.residuals[k] - intel.residuals[k]) <= tolerance &&
                       back.camera_masks[k] == intel.camera_masks[k];
        }
        EXPECT_EQ(measured, 1854u * 41u - 550u - 3u);  // the lab's fills and RSHN's missing frames apart
        EXPECT_EQ(carried, measured);
    }
    // A take with no residuals of its own (synthesized) gets the plain "measured" mark, which reads
    // back as one step and no camera.
    const MarkerTake plain = reencode(synthetic(2, 4), Processor::intel);
    ASSERT_TRUE(plain.has_residuals());
    EXPECT_NEAR(plain.residuals[0], 0.1e-3, 1e-9);
    EXPECT_EQ(plain.camera_masks[0], 0);
}

// The residual word of each sample, by hand from the bytes (Intel, float and int16): 1 measured,
// 0 filled (MarkerTake::filled: the cleaning stage's, C3D's "result of interpolation"), -1
// missing; and the flags read back.
TEST(C3dWriter, FilledSamplesGetResidualZeroAndReadBackFilled) {
    MarkerTake take = synthetic(2, 4);  // MK1 missing in frame 1
    take.mark_filled(2, 0);
    take.mark_filled(3, 1);
    for (C3dStorage s : {C3dStorage::float32, C3dStorage::int16}) {
        SCOPED_TRACE(s == C3dStorage::float32 ? "float" : "int16");
        C3dWriteOptions o;
        o.storage = s;
        const auto bytes = encode_c3d(take, o);
        const std::size_t block = bytes[16] | std::size_t(bytes[17]) << 8;
        const std::size_t word = s == C3dStorage::float32 ? 4 : 2;
        auto residual = [&](std::size_t f, std::size_t m) {
            const std::uint8_t* at = bytes.data() + (block - 1) * 512 + (f * 2 + m) * 4 * word + 3 * word;
            if (word == 2) return double(std::int16_t(at[0] | at[1] << 8));
            float v;
            std::memcpy(&v, at, 4);
            return double(v);
        };
        const double expected[4][2] = {{1, 1}, {1, -1}, {0, 1}, {1, 0}};
        for (std::size_t f = 0; f < 4; ++f)
            for (std::size_t m = 0; m < 2; ++m) EXPECT_EQ(residual(f, m), expected[f][m]) << "frame " << f << " MK" << m;
        const MarkerTake back = read_c3d_bytes(bytes, "filled.c3d");
        for (std::size_t f = 0; f < 4; ++f)
            for (std::size_t m = 0; m < 2; ++m) EXPECT_EQ(back.filled(f, m), take.filled(f, m)) << "frame " << f << " MK" << m;
        EXPECT_FALSE(back.visible(1, 1));
        ASSERT_EQ(back.provenance.warnings.size(), 1u);
        EXPECT_EQ(back.provenance.warnings[0],
                  "2 samples of 2 markers filled by the file's writer (residual 0): kept but not used as measurements");
    }
    // Without fills every sample reads back measured, and nothing is said.
    const MarkerTake plain = read_c3d_bytes(encode_c3d(synthetic(2, 4), {}), "plain.c3d");
    for (std::size_t f = 0; f < 4; ++f) EXPECT_FALSE(plain.filled(f, 0) || plain.filled(f, 1));
    EXPECT_TRUE(plain.provenance.warnings.empty());
}

// Byte-level check of the encodings, computed by hand, independent of the reader. The first
// value of the cmu data section is -158.7415313720703 = IEEE single 0xC31EBDD5 (Intel bytes
// d5 bd 1e c3, see c3d_reader_test). MIPS stores it big-endian: c3 1e bd d5. DEC F_floating has
// the exponent biased by 2 more (0.1m x 2^(e-128) vs 1.m x 2^(E-127)): bits 0xC41EBDD5, stored
// as the high word then the low word, each little-endian: 1e c4 d5 bd.
TEST(C3dWriter, FloatBytesOfEachProcessor) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    const MarkerTake t = read_c3d(path);
    auto first_value = [&](Processor p) {
        C3dWriteOptions o;
        o.processor = p;
        const auto bytes = encode_c3d(t, o);
        // Parameter section header byte 3 holds the processor type.
        EXPECT_EQ(bytes[512 + 3], std::uint8_t(p));
        // Header word 9: the first data block.
        const std::size_t block = p == Processor::mips ? (std::size_t(bytes[16]) << 8 | bytes[17]) : (bytes[16] | std::size_t(bytes[17]) << 8);
        const std::size_t at = (block - 1) * 512;
        return std::vector<int>{bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]};
    };
    EXPECT_EQ(first_value(Processor::intel), (std::vector<int>{0xd5, 0xbd, 0x1e, 0xc3}));
    EXPECT_EQ(first_value(Processor::mips), (std::vector<int>{0xc3, 0x1e, 0xbd, 0xd5}));
    EXPECT_EQ(first_value(Processor::dec), (std::vector<int>{0x1e, 0xc4, 0xd5, 0xbd}));
}

TEST(C3dWriter, ComputedPointsAndAnalogSurviveEveryProcessor) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/pig_movement_trial.c3d"));
    const MarkerTake pig = read_c3d(path);
    for (Processor p : {Processor::intel, Processor::dec, Processor::mips}) {
        SCOPED_TRACE(c3d::processor_name(p));
        const MarkerTake t = reencode(pig, p);
        EXPECT_EQ(t.names(), pig.names());
        EXPECT_EQ(t.computed.names, pig.computed.names);
        EXPECT_EQ(t.computed.kinds, pig.computed.kinds);
        EXPECT_TRUE(bitwise_equal(t.positions(), pig.positions()));
        const bool dec = p == Processor::dec;
        EXPECT_TRUE(dec ? bitwise_equal_but_zero_sign(t.computed.values, pig.computed.values)
                        : bitwise_equal(t.computed.values, pig.computed.values));
        EXPECT_EQ(t.analog.names, pig.analog.names);
        EXPECT_EQ(t.analog.rate_hz, 1080.0);
        EXPECT_TRUE(dec ? bitwise_equal_but_zero_sign(t.analog.samples, pig.analog.samples)
                        : bitwise_equal(t.analog.samples, pig.analog.samples));
        EXPECT_EQ(t.first_frame, 695u);
    }
}

TEST(C3dWriter, Int16StorageWithinHalfAScaleStep) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    const MarkerTake ref = read_c3d(path);
    for (Processor p : {Processor::intel, Processor::dec, Processor::mips}) {
        SCOPED_TRACE(c3d::processor_name(p));
        const double scale_mm = 0.1;
        const MarkerTake t = reencode(ref, p, C3dStorage::int16, scale_mm);
        EXPECT_EQ(t.provenance.storage, "int16");
        ASSERT_EQ(t.positions().size(), ref.positions().size());
        double worst = 0;
        for (std::size_t i = 0; i < ref.positions().size(); ++i) {
            const double a = ref.positions()[i], b = t.positions()[i];
            ASSERT_EQ(std::isnan(a), std::isnan(b)) << i;
            if (!std::isnan(a)) worst = std::max(worst, std::fabs(a - b));
        }
        // Half a step, plus the rounding of POINT:SCALE to float32 times the largest count.
        EXPECT_LE(worst, 0.5 * scale_mm * 0.001 * (1 + 1e-6) + 3276.7 * 1e-3 * 1e-7);
        EXPECT_GT(worst, 0.0);  // it really was quantised
    }
}

TEST(C3dWriter, Int16RefusesValuesOutOfRange) {
    MarkerTake t = synthetic(2, 2);
    t.at(0, 0) = Eigen::Vector3d(4.0, 0, 0);  // 4000 mm / 0.1 mm = 40000 > 32767
    C3dWriteOptions o;
    o.storage = C3dStorage::int16;
    EXPECT_THROW(encode_c3d(t, o, "big.c3d"), FormatError);
}

TEST(C3dWriter, MoreThan65535FramesGoThroughTrial) {
    const MarkerTake t = synthetic(1, 70000, 1000.0);
    const MarkerTake back = read_c3d_bytes(encode_c3d(t, {}), "long.c3d");
    EXPECT_EQ(back.frame_count(), 70000u);
    EXPECT_EQ(back.provenance.metadata.at("frame_count_source"), "TRIAL");
    EXPECT_EQ(back.at(69999, 0).x(), double(float(0.001 * 69999 * 1000.0)) * 0.001);
}

TEST(C3dWriter, MoreThan255LabelsUseLabels2) {
    const MarkerTake t = synthetic(300, 3);
    const MarkerTake back = read_c3d_bytes(encode_c3d(t, {}), "many.c3d");
    EXPECT_EQ(back.names(), t.names());
    EXPECT_EQ(back.names()[299], "MK299");
    EXPECT_FALSE(back.visible(1, 1));
    EXPECT_TRUE(back.visible(1, 2));
}

TEST(C3dWriter, EventsSubjectAndFileOnDisk) {
    MarkerTake t = synthetic(3, 10);
    t.subject = "Anna";
    t.first_frame = 17;
    t.events.push_back({"Foot Strike", "Left", 0.05});
    t.events.push_back({"Foot Off", "Right", 75.5});
    const std::string dir = test::temp_dir("c3d-writer");
    const std::string file = dir + "/take.c3d";
    write_c3d(t, file, {});
    const MarkerTake back = read_c3d(file);
    EXPECT_EQ(back.subject, "Anna");
    EXPECT_EQ(back.names()[0], "MK0");
    EXPECT_EQ(back.first_frame, 17u);
    ASSERT_EQ(back.events.size(), 2u);
    EXPECT_EQ(back.events[0].label, "Foot Strike");
    EXPECT_EQ(back.events[0].context, "Left");
    EXPECT_NEAR(back.events[0].time_s, 0.05, 1e-7);
    EXPECT_NEAR(back.events[1].time_s, 75.5, 1e-5);  // stored as 1 minute + 15.5 s
    EXPECT_EQ(back.events[1].context, "Right");
    std::filesystem::remove_all(dir);
}

TEST(C3dWriter, EmptyTakeRoundTrips) {
    const MarkerTake back = read_c3d_bytes(encode_c3d(synthetic(2, 0), {}), "empty-take.c3d");
    EXPECT_EQ(back.frame_count(), 0u);
    EXPECT_EQ(back.marker_count(), 2u);
    EXPECT_TRUE(back.provenance.warnings.empty());
}

TEST(C3dWriter, RefusesWhatC3dCannotHold) {
    MarkerTake t = synthetic(2, 2);
    C3dWriteOptions o;
    o.units = "furlong";
    EXPECT_THROW(encode_c3d(t, o, "x.c3d"), FormatError);
    t.at(0, 0) = Eigen::Vector3d(1e36, 0, 0);  // 1e39 mm: beyond float32 and DEC range
    EXPECT_THROW(encode_c3d(t, {}, "x.c3d"), FormatError);
}

}  // namespace
}  // namespace mimic
