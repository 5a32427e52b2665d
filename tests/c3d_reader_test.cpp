// C3D reader on the real takes in ../shared/data/mocap. Expected values come from an independent
// hand decode of the bytes with python3 struct (little-endian float32, all three files are
// Intel/84 with real storage, POINT:SCALE < 0):
//   header: byte 0 = parameter block, byte 1 = 0x50; parameter section header byte 3 = 84;
//   frame f, point i of the data section at (DATA_START - 1) * 512 + f * frame_bytes + i * 16,
//   four float32 X Y Z residual; frame_bytes = 16 * points + 4 * analog values per frame.
// Each constant below cites the offset it was read at and the float it holds (printed by
// Python as the shortest decimal that round-trips, so the literal is exactly that float).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "formats/c3d_reader.hpp"
#include "formats/format_error.hpp"
#include "tests/test_support.hpp"

namespace mimic {
namespace {

std::vector<std::uint8_t> file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t computed_index(const MarkerTake& t, const std::string& name) {
    auto it = std::find(t.computed.names.begin(), t.computed.names.end(), name);
    EXPECT_NE(it, t.computed.names.end()) << name;
    return std::size_t(it - t.computed.names.begin());
}

std::size_t count_kind(const MarkerTake& t, const std::string& kind) {
    return std::size_t(std::count(t.computed.kinds.begin(), t.computed.kinds.end(), kind));
}

TEST(C3dReader, CmuTakeWithSubjectPrefix) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    const MarkerTake t = read_c3d(path);
    // Parameters (decoded by hand): POINT:USED 41, POINT:FRAMES 1854, POINT:RATE 120.0,
    // POINT:SCALE -0.05, POINT:UNITS "mm", DATA_START 13, SUBJECTS:LABEL_PREFIXES "TakeoMonday:".
    EXPECT_EQ(t.marker_count(), 41u);
    EXPECT_EQ(t.frame_count(), 1854u);
    EXPECT_EQ(t.rate_hz(), 120.0);
    EXPECT_EQ(t.first_frame, 1u);
    EXPECT_EQ(t.subject, "TakeoMonday");
    EXPECT_EQ(t.names().front(), "RBWT");
    EXPECT_EQ(t.names().back(), "RSHN");
    EXPECT_EQ(t.find("LFHD"), 33);
    EXPECT_EQ(t.find("TakeoMonday:LFHD"), -1);
    EXPECT_EQ(t.descriptions.front(), "Right back waist");
    EXPECT_TRUE(t.computed.names.empty());
    EXPECT_TRUE(t.analog.names.empty());
    EXPECT_EQ(t.provenance.format, "c3d");
    EXPECT_EQ(t.provenance.processor, "intel");
    EXPECT_EQ(t.provenance.storage, "float");
    EXPECT_EQ(t.provenance.source_units, "mm");
    EXPECT_EQ(t.provenance.to_metres, 0.001);
    EXPECT_EQ(t.provenance.metadata.at("subject"), "TakeoMonday");
    EXPECT_EQ(t.provenance.metadata.at("subject_prefix"), "TakeoMonday:");
    ASSERT_EQ(t.provenance.warnings.size(), 1u);
    EXPECT_EQ(t.provenance.warnings[0],
              "550 samples of 8 markers filled by the file's writer (residual 0): kept but not used as measurements");

    // Offset 6144 (frame 0, RBWT): d5bd1ec3 963a0544 9adb7944 00a07945
    //   = -158.7415313720703, 532.9154052734375, 999.4312744140625, residual 3994.0.
    EXPECT_EQ(t.at(0, 0).x(), -158.7415313720703 * 0.001);
    EXPECT_EQ(t.at(0, 0).y(), 532.9154052734375 * 0.001);
    EXPECT_EQ(t.at(0, 0).z(), 999.4312744140625 * 0.001);
    // Offset 6144 + 1000 * 656 + 33 * 16 = 662672 (frame 1000, LFHD): a8b54543 c0470344 328ac744
    //   = 197.7095947265625, 525.12109375, 1596.318603515625, residual 31700.0.
    EXPECT_EQ(t.at(1000, 33).x(), 197.7095947265625 * 0.001);
    EXPECT_EQ(t.at(1000, 33).y(), 525.12109375 * 0.001);
    EXPECT_EQ(t.at(1000, 33).z(), 1596.318603515625 * 0.001);
    // Offset 1222352 (last frame, RSHN, the last 16 bytes of the file): -181.55911254882812,
    // 391.2465515136719, 371.7879333496094, residual 24486.0.
    EXPECT_EQ(t.at(1853, 40).x(), -181.55911254882812 * 0.001);
    EXPECT_EQ(t.at(1853, 40).z(), 371.7879333496094 * 0.001);
    // RSHN's residual is negative in frames 0, 1 and 2 only (offset 6784: 0, 0, 0, -32748.0).
    EXPECT_FALSE(t.visible(0, 40));
    EXPECT_FALSE(t.visible(2, 40));
    EXPECT_TRUE(t.visible(3, 40));
    EXPECT_TRUE(std::isnan(t.at(0, 40).x()));
    EXPECT_EQ(gap_stats(t, 40).missing_frames, 3u);
    std::size_t missing = 0;
    for (std::size_t m = 0; m < t.marker_count(); ++m) missing += gap_stats(t, m).missing_frames;
    EXPECT_EQ(missing, 3u);  // every other sample of the take has a non-negative residual

    // The CMU lab's own fills: residual word 0 (no residual, no camera) inside tracks whose other
    // samples carry residuals. LFRM (marker 6) from frame 846 to 895: offset 6144 + 846 * 656 +
    // 6 * 16 + 12 holds 0.0, frame 845's word 7880.0 (camera mask 30, residual 10.0 mm).
    const int lfrm = t.find("LFRM");
    ASSERT_EQ(lfrm, 6);
    EXPECT_FALSE(t.filled(845, 6));
    EXPECT_TRUE(t.filled(846, 6));
    EXPECT_TRUE(t.filled(895, 6));
    EXPECT_FALSE(t.filled(896, 6));
    EXPECT_TRUE(t.visible(870, 6));  // kept: the lab's estimate, not a missing sample
    std::size_t filled = 0, lfwt = 0, rbhd = 0;
    for (std::size_t f = 0; f < t.frame_count(); ++f)
        for (std::size_t m = 0; m < t.marker_count(); ++m) filled += t.filled(f, m);
    for (std::size_t f = 0; f < t.frame_count(); ++f) lfwt += t.filled(f, std::size_t(t.find("LFWT")));
    for (std::size_t f = 255; f < 289; ++f) rbhd += t.filled(f, std::size_t(t.find("RBHD")));
    EXPECT_EQ(filled, 550u);
    EXPECT_EQ(lfwt, 310u);  // the longest: frames 1281-1500
    EXPECT_EQ(rbhd, 34u);
}

TEST(C3dReader, PlugInGaitMovementKeepsComputedPointsApart) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/pig_movement_trial.c3d"));
    const MarkerTake t = read_c3d(path);
    // 239 points: 39 markers; 26 ANGLES, 20 FORCES, 18 MOMENTS, 16 POWERS, 2 MODELED_MARKERS
    // (POINT group lists), 42 unlabelled *115..*156, 19 Plug-in Gait segments x 4 (PELO PELA ...).
    EXPECT_EQ(t.marker_count(), 39u);
    EXPECT_EQ(t.computed.names.size(), 200u);
    EXPECT_EQ(count_kind(t, "angle"), 26u);
    EXPECT_EQ(count_kind(t, "force"), 20u);
    EXPECT_EQ(count_kind(t, "moment"), 18u);
    EXPECT_EQ(count_kind(t, "power"), 16u);
    EXPECT_EQ(count_kind(t, "modeled"), 2u);
    EXPECT_EQ(count_kind(t, "unlabelled"), 42u);
    EXPECT_EQ(count_kind(t, "segment"), 76u);
    EXPECT_EQ(t.frame_count(), 323u);
    EXPECT_EQ(t.rate_hz(), 120.0);
    EXPECT_EQ(t.first_frame, 695u);  // header word 4 = 695 = TRIAL:ACTUAL_START_FIELD
    EXPECT_TRUE(t.subject.empty());  // SUBJECTS:USES_PREFIXES 0, labels unprefixed
    EXPECT_EQ(t.names()[0], "LBHD");
    EXPECT_EQ(t.names()[34], "RBHD");
    EXPECT_EQ(t.names()[38], "LHEE");
    for (const char* m : {"LASI", "RASI", "LPSI", "RPSI", "LKNE", "RANK", "LFHD", "C7"}) EXPECT_GE(t.find(m), 0) << m;
    for (const char* c : {"PELO", "*115", "LHipAngles", "CentreOfMass"}) EXPECT_EQ(t.find(c), -1) << c;
    EXPECT_EQ(t.provenance.metadata.at("manufacturer_SOFTWARE"), "Vicon Nexus");

    // Data at (99 - 1) * 512 = 50176, frame bytes 239 * 16 + 621 * 4 = 6308.
    // Offset 50176 + 100 * 6308 = 680976 (frame 100, LBHD): 740.0979614257812, 248.03126525878906,
    // 2075.6220703125, residual 0.0.
    EXPECT_EQ(t.at(100, 0).x(), 740.0979614257812 * 0.001);
    EXPECT_EQ(t.at(100, 0).y(), 248.03126525878906 * 0.001);
    EXPECT_EQ(t.at(100, 0).z(), 2075.6220703125 * 0.001);
    // Offset 682800 (frame 100, point 114 LHEE): 644.9641723632812, 185.75592041015625, 553.4369506835938.
    EXPECT_EQ(t.at(100, 38).x(), 644.9641723632812 * 0.001);
    EXPECT_EQ(t.at(100, 38).z(), 553.4369506835938 * 0.001);

    const auto& v = t.computed.values;
    const std::size_t nc = t.computed.names.size();
    // Offset 683488 (frame 100, point 157 LHipAngles): 34.674598693847656, -2.0217831134796143,
    // 34.416439056396484 degrees, kept as stored.
    const std::size_t hip = computed_index(t, "LHipAngles");
    EXPECT_EQ(t.computed.kinds[hip], "angle");
    EXPECT_EQ(v[(100 * nc + hip) * 3 + 0], 34.674598693847656);
    EXPECT_EQ(v[(100 * nc + hip) * 3 + 1], -2.0217831134796143);
    // Offset 684768 (frame 100, point 237 CentreOfMass, modeled): 685.8573608398438 mm -> metres.
    const std::size_t com = computed_index(t, "CentreOfMass");
    EXPECT_EQ(t.computed.kinds[com], "modeled");
    EXPECT_EQ(v[(100 * nc + com) * 3 + 0], 685.8573608398438 * 0.001);
    // Point 127 "*127": residual -1.0 at frames 0 and 146..151 (offset 52208: 0, 0, 0, -1.0);
    // frame 100 (offset 683008) = 628.3040771484375 mm.
    const std::size_t star = computed_index(t, "*127");
    EXPECT_EQ(t.computed.kinds[star], "unlabelled");
    EXPECT_TRUE(std::isnan(v[(0 * nc + star) * 3]));
    EXPECT_TRUE(std::isnan(v[(146 * nc + star) * 3]));
    EXPECT_TRUE(std::isnan(v[(151 * nc + star) * 3]));
    EXPECT_EQ(v[(100 * nc + star) * 3], 628.3040771484375 * 0.001);
    EXPECT_EQ(v[(152 * nc + star) * 3] == v[(152 * nc + star) * 3], true);  // visible again
    const std::size_t pelo = computed_index(t, "PELO");
    EXPECT_EQ(t.computed.kinds[pelo], "segment");
    EXPECT_EQ(v[(100 * nc + pelo) * 3 + 2], 1367.4794921875 * 0.001);  // offset 681520

    // ANALOG: USED 69, RATE 1080, header word 3 = 621 = 69 x 9 values a frame, SCALE 1, OFFSET 0,
    // GEN_SCALE 1. The first analog value of frame 0 is at 50176 + 239 * 16 = 54000: -8.940258026123047.
    EXPECT_EQ(t.analog.names.size(), 69u);
    EXPECT_EQ(t.analog.names[2], "Force.Fz1");
    EXPECT_EQ(t.analog.units[2], "N");
    EXPECT_EQ(t.analog.units[3], "Nmm");
    EXPECT_EQ(t.analog.rate_hz, 1080.0);
    ASSERT_EQ(t.analog.samples.size(), 323u * 9 * 69);
    EXPECT_EQ(t.analog.samples[0], -8.940258026123047);
    EXPECT_EQ(t.analog.samples[3], -253.53416442871094);
    // Frame 100, sub-sample 4, channel 2 (Force.Fz1) at 680976 + 3824 + (4 * 69 + 2) * 4 = 685912.
    EXPECT_EQ(t.analog.samples[(100 * 9 + 4) * 69 + 2], -16.622840881347656);
    EXPECT_TRUE(t.events.empty());  // EVENT:USED 0
}

TEST(C3dReader, PlugInGaitStatic) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/pig_static_trial.c3d"));
    const MarkerTake t = read_c3d(path);
    // 179 points = 39 markers + 26 angles + 38 unlabelled (*115..*152) + 76 segment points.
    EXPECT_EQ(t.marker_count(), 39u);
    EXPECT_EQ(t.computed.names.size(), 140u);
    EXPECT_EQ(count_kind(t, "angle"), 26u);
    EXPECT_EQ(count_kind(t, "unlabelled"), 38u);
    EXPECT_EQ(count_kind(t, "segment"), 76u);
    EXPECT_EQ(t.frame_count(), 498u);
    EXPECT_EQ(t.rate_hz(), 120.0);
    EXPECT_EQ(t.first_frame, 1u);
    EXPECT_EQ(t.names()[0], "LFHD");
    EXPECT_EQ(t.names()[38], "RTOE");
    // Data at (80 - 1) * 512 = 40448, frame bytes 179 * 16 + 621 * 4 = 5348.
    // Offset 40448: -580.0468139648438, 320.3043212890625, 1435.9871826171875 (frame 0, LFHD).
    EXPECT_EQ(t.at(0, 0).x(), -580.0468139648438 * 0.001);
    EXPECT_EQ(t.at(0, 0).y(), 320.3043212890625 * 0.001);
    EXPECT_EQ(t.at(0, 0).z(), 1435.9871826171875 * 0.001);
    // Offset 40448 + 497 * 5348 = 2698404 (last frame, LFHD): -575.8925170898438, 321.546875.
    EXPECT_EQ(t.at(497, 0).x(), -575.8925170898438 * 0.001);
    EXPECT_EQ(t.at(497, 0).y(), 321.546875 * 0.001);
    EXPECT_EQ(t.analog.samples.size(), 498u * 621);
}

TEST(C3dReader, BytesAndPathAgree) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    const auto bytes = file_bytes(path);
    const MarkerTake a = read_c3d(path);
    const MarkerTake b = read_c3d_bytes(bytes, "memory.c3d");
    EXPECT_EQ(b.provenance.file, "memory.c3d");
    EXPECT_EQ(a.names(), b.names());
    EXPECT_EQ(0, std::memcmp(a.positions().data(), b.positions().data(), a.positions().size() * sizeof(double)));
}

}  // namespace
}  // namespace mimic
