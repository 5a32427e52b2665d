// C3D files assembled byte by byte in the test, independent of our writer: parameter records
// written out as the C3D User Guide lays them out (int8 name length, int8 group id, name, int16
// offset to the next record counted from the offset field, type, dims, data, description), to
// check the variants our writer never produces: POINT:FRAMES as a real, positive POINT:SCALE
// with cm units, counts only in the header, descriptions on groups.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "formats/c3d_reader.hpp"
#include "formats/format_error.hpp"

namespace mimic {
namespace {

using Bytes = std::vector<std::uint8_t>;

void put16(Bytes& b, std::size_t at, int v) { b[at] = std::uint8_t(v & 0xff), b[at + 1] = std::uint8_t((v >> 8) & 0xff); }
Bytes i16(int v) { return {std::uint8_t(v & 0xff), std::uint8_t((v >> 8) & 0xff)}; }
Bytes f32(float v) { Bytes b(4); std::memcpy(b.data(), &v, 4); return b; }  // Intel order (x86 test host)

class Records {
public:
    void group(int id, const std::string& name, const std::string& description) {
        Bytes body = {std::uint8_t(description.size())};
        body.insert(body.end(), description.begin(), description.end());
        record(-id, name, body);
    }
    // type -1/1/2/4, dims, raw data bytes.
    void parameter(int id, const std::string& name, int type, const Bytes& dims, const Bytes& data) {
        Bytes body = {std::uint8_t(std::int8_t(type)), std::uint8_t(dims.size())};
        body.insert(body.end(), dims.begin(), dims.end());
        body.insert(body.end(), data.begin(), data.end());
        body.push_back(0);  // no description
        record(id, name, body);
    }
    void text(int id, const std::string& name, const std::string& s) {
        parameter(id, name, -1, {std::uint8_t(s.size())}, Bytes(s.begin(), s.end()));
    }
    Bytes finish() {  // last record: offset 0
        put16(b_, last_, 0);
        return b_;
    }

private:
    void record(int id, const std::string& name, const Bytes& body) {
        if (last_) put16(b_, last_, int(b_.size() - last_));
        b_.push_back(std::uint8_t(name.size()));
        b_.push_back(std::uint8_t(std::int8_t(id)));
        b_.insert(b_.end(), name.begin(), name.end());
        last_ = b_.size();
        b_.push_back(0), b_.push_back(0);
        b_.insert(b_.end(), body.begin(), body.end());
    }
    Bytes b_;
    std::size_t last_ = 0;
};

// Header block + one parameter block + data from block 3: 2 points "A", "B".
Bytes assemble(Records& r, int header_first, int header_last, float header_rate, const Bytes& data) {
    Bytes file(1024, 0);
    file[0] = 2, file[1] = 0x50;
    put16(file, 2, 2);             // word 2: points
    put16(file, 6, header_first);  // word 4
    put16(file, 8, header_last);   // word 5
    put16(file, 16, 3);            // word 9: data start block
    std::memcpy(&file[20], &header_rate, 4);
    const Bytes params = r.finish();
    EXPECT_LE(params.size() + 4, 512u);
    file[512] = 1, file[513] = 0x50, file[514] = 1, file[515] = 84;
    std::copy(params.begin(), params.end(), file.begin() + 516);
    file.insert(file.end(), data.begin(), data.end());
    return file;
}

// int16 samples: point m of frame f at x = 10 f + m, y = -7, z = 300, residual 0; B missing in
// frame 1 (residual -1).
Bytes int16_data(int frames) {
    Bytes d;
    for (int f = 0; f < frames; ++f)
        for (int m = 0; m < 2; ++m)
            for (int v : {10 * f + m, -7, 300, (m == 1 && f == 1) ? -1 : 0}) {
                const Bytes w = i16(v);
                d.insert(d.end(), w.begin(), w.end());
            }
    return d;
}

TEST(C3dHandBuilt, RealFrameCountPositiveScaleAndCentimetres) {
    Records r;
    r.group(1, "POINT", "3-D point parameters");
    r.parameter(1, "USED", 2, {}, i16(2));
    r.parameter(1, "FRAMES", 4, {}, f32(3.0f));  // a real, as some writers store it
    r.parameter(1, "SCALE", 4, {}, f32(0.5f));   // > 0: int16 storage, value x 0.5
    r.parameter(1, "RATE", 4, {}, f32(50.0f));
    r.text(1, "UNITS", "cm");
    r.parameter(1, "LABELS", -1, {4, 2}, {'A', ' ', ' ', ' ', 'B', ' ', ' ', ' '});
    const MarkerTake t = read_c3d_bytes(assemble(r, 1, 3, 50.0f, int16_data(4)), "hand.c3d");
    EXPECT_EQ(t.frame_count(), 3u);  // POINT:FRAMES wins over the 4 frames of data
    EXPECT_EQ(t.rate_hz(), 50.0);
    EXPECT_EQ(t.provenance.storage, "int16");
    EXPECT_EQ(t.provenance.source_units, "cm");
    EXPECT_EQ(t.provenance.to_metres, 0.01);
    EXPECT_EQ(t.names(), (std::vector<std::string>{"A", "B"}));
    EXPECT_DOUBLE_EQ(t.at(2, 1).x(), 21 * 0.5 * 0.01);
    EXPECT_DOUBLE_EQ(t.at(2, 1).y(), -7 * 0.5 * 0.01);
    EXPECT_DOUBLE_EQ(t.at(2, 1).z(), 300 * 0.5 * 0.01);
    EXPECT_FALSE(t.visible(1, 1));
    EXPECT_TRUE(t.visible(1, 0));
}

TEST(C3dHandBuilt, ZeroParameterBlockCountReadsUpToTheData) {
    Records r;
    r.group(1, "POINT", "");
    r.parameter(1, "SCALE", 4, {}, f32(1.0f));
    r.parameter(1, "FRAMES", 2, {}, i16(2));
    r.parameter(1, "LABELS", -1, {1, 2}, {'A', 'B'});
    Bytes b = assemble(r, 1, 2, 30.0f, int16_data(2));
    b[514] = 0;  // parameter section header byte 3: number of parameter blocks
    const MarkerTake t = read_c3d_bytes(b, "nocount.c3d");
    EXPECT_EQ(t.frame_count(), 2u);
    EXPECT_EQ(t.names(), (std::vector<std::string>{"A", "B"}));
    bool warned = false;
    for (const auto& w : t.provenance.warnings) warned |= w.find("no block count; read up to byte 1024") != std::string::npos;
    EXPECT_TRUE(warned);
}

TEST(C3dHandBuilt, CountsFromTheHeaderWhenParametersAreSilent) {
    Records r;
    r.group(1, "POINT", "");
    r.parameter(1, "SCALE", 4, {}, f32(1.0f));
    r.parameter(1, "LABELS", -1, {1, 2}, {'A', 'B'});
    // No USED, FRAMES, RATE, UNITS: header words 2 (points), 4..5 (frames 5..6), rate 25 Hz; mm.
    const MarkerTake t = read_c3d_bytes(assemble(r, 5, 6, 25.0f, int16_data(3)), "header.c3d");
    EXPECT_EQ(t.frame_count(), 2u);
    EXPECT_EQ(t.first_frame, 5u);
    EXPECT_EQ(t.rate_hz(), 25.0);
    EXPECT_EQ(t.provenance.to_metres, 0.001);
    EXPECT_EQ(t.provenance.metadata.at("frame_count_source"), "header");
    EXPECT_DOUBLE_EQ(t.at(1, 0).x(), 10 * 0.001);
    // Header frame numbers that make no range (last < first): read every whole frame there is.
    Records r2;
    r2.group(1, "POINT", "");
    r2.parameter(1, "SCALE", 4, {}, f32(1.0f));
    r2.parameter(1, "LABELS", -1, {1, 2}, {'A', 'B'});
    const MarkerTake all = read_c3d_bytes(assemble(r2, 9, 0, 25.0f, int16_data(3)), "header.c3d");
    EXPECT_EQ(all.frame_count(), 3u);
    EXPECT_EQ(all.provenance.metadata.at("frame_count_source"), "file size");
}

TEST(C3dHandBuilt, ParametersBeforeTheirGroupAndUnknownTypes) {
    Records r;
    // The guide allows records in any order: parameters may precede their group record.
    r.parameter(1, "LABELS", -1, {1, 2}, {'A', 'B'});
    r.parameter(1, "ODD", 3, {}, {0, 0, 0});  // type 3 does not exist: skipped with a warning
    r.parameter(1, "SCALE", 4, {}, f32(-1.0f));
    r.group(1, "POINT", "");
    r.parameter(1, "FRAMES", 2, {}, i16(1));
    Bytes data;
    for (float v : {1.0f, 2.0f, 3.0f, 0.0f, 4.0f, 5.0f, 6.0f, -1.0f}) {
        const Bytes w = f32(v);
        data.insert(data.end(), w.begin(), w.end());
    }
    const MarkerTake t = read_c3d_bytes(assemble(r, 1, 1, 10.0f, data), "order.c3d");
    EXPECT_EQ(t.frame_count(), 1u);
    EXPECT_EQ(t.provenance.storage, "float");
    EXPECT_EQ(t.at(0, 0), Eigen::Vector3d(0.001, 0.002, 0.003));
    EXPECT_FALSE(t.visible(0, 1));  // residual -1.0
    bool warned = false;
    for (const auto& w : t.provenance.warnings) warned |= w.find("'ODD' has unknown type 3") != std::string::npos;
    EXPECT_TRUE(warned);
}

TEST(C3dHandBuilt, ZeroResidualsInAMeasuredTrackAreTheWritersFills) {
    // Float storage, 2 points, 4 frames. A carries camera residuals (3994.0, 31700.0 as in CMU's
    // files) except in frames 1 and 2, where the word is 0.0: interpolated by the software that
    // wrote the file (C3D User Guide, "3D point residuals"). B is 0.0 throughout, as in a filtered
    // or fully processed file: nothing tells its measurements from fills, so it stays measured.
    Records r;
    r.group(1, "POINT", "");
    r.parameter(1, "SCALE", 4, {}, f32(-0.05f));
    r.parameter(1, "FRAMES", 2, {}, i16(4));
    r.parameter(1, "LABELS", -1, {1, 2}, {'A', 'B'});
    const float a_residual[] = {3994.0f, 0.0f, 0.0f, 31700.0f};
    Bytes data;
    for (int f = 0; f < 4; ++f)
        for (int m = 0; m < 2; ++m)
            for (float v : {float(10 * f + m), -7.0f, 300.0f, m == 0 ? a_residual[f] : 0.0f}) {
                const Bytes w = f32(v);
                data.insert(data.end(), w.begin(), w.end());
            }
    const MarkerTake t = read_c3d_bytes(assemble(r, 1, 4, 100.0f, data), "fills.c3d");
    ASSERT_EQ(t.frame_count(), 4u);
    EXPECT_FALSE(t.filled(0, 0));
    EXPECT_TRUE(t.filled(1, 0));
    EXPECT_TRUE(t.filled(2, 0));
    EXPECT_FALSE(t.filled(3, 0));
    EXPECT_TRUE(t.visible(1, 0));
    EXPECT_DOUBLE_EQ(t.at(1, 0).x(), 0.010);
    for (std::size_t f = 0; f < 4; ++f) EXPECT_FALSE(t.filled(f, 1));
    // The residuals themselves: 3994 = 0x0F9A is cameras 1-4 and 154 steps of 0.05 mm, 31700 =
    // 0x7BD4 cameras 1, 2, 4, 5, 6, 7 and 212 steps; none for the fills, nor for B (residual 0).
    ASSERT_TRUE(t.has_residuals());
    EXPECT_NEAR(t.residuals[0], 154 * 0.05e-3, 1e-9);
    EXPECT_EQ(t.camera_masks[0], 0x0F);
    EXPECT_NEAR(t.residuals[3 * 2], 212 * 0.05e-3, 1e-9);
    EXPECT_EQ(t.camera_masks[3 * 2], 0x7B);
    for (std::size_t f : {1, 2}) EXPECT_TRUE(std::isnan(t.residuals[f * 2]));
    for (std::size_t f = 0; f < 4; ++f) EXPECT_TRUE(std::isnan(t.residuals[f * 2 + 1]));
    ASSERT_EQ(t.provenance.warnings.size(), 1u);
    EXPECT_EQ(t.provenance.warnings[0],
              "2 samples of 1 marker filled by the file's writer (residual 0): kept but not used as measurements");
}

}  // namespace
}  // namespace mimic
