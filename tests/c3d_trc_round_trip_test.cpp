// C3D -> TRC -> read back: every marker, frame and coordinate survives within the printed precision.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "formats/c3d_reader.hpp"
#include "formats/marker_writers.hpp"
#include "formats/trc_reader.hpp"
#include "test_support.hpp"

using namespace mimic;

class C3dToTrc : public ::testing::TestWithParam<const char*> {};

TEST_P(C3dToTrc, RoundTripsWithinPrintPrecision) {
    MIMIC_REQUIRE_FILE(path, test::data_file(std::string("mocap/") + GetParam()));
    const MarkerTake c3d = read_c3d(path);
    const std::string dir = test::temp_dir("c3d-trc");
    const std::string trc_path = dir + "/take.trc";
    TrcWriteOptions options;
    options.units = "mm";
    options.precision = 5;  // 0.01 micrometre: half a unit of the last digit is 5e-9 m
    write_trc(c3d, trc_path, options);
    const MarkerTake back = read_trc(trc_path);

    ASSERT_EQ(back.frame_count(), c3d.frame_count());
    ASSERT_EQ(back.names(), c3d.names());
    EXPECT_DOUBLE_EQ(back.rate_hz(), c3d.rate_hz());
    double worst = 0.0;
    std::size_t missing = 0;
    for (std::size_t f = 0; f < c3d.frame_count(); ++f)
        for (std::size_t m = 0; m < c3d.marker_count(); ++m) {
            ASSERT_EQ(back.visible(f, m), c3d.visible(f, m)) << "frame " << f << " marker " << c3d.names()[m];
            if (!c3d.visible(f, m)) {
                ++missing;
                continue;
            }
            worst = std::max(worst, (back.at(f, m) - c3d.at(f, m)).cwiseAbs().maxCoeff());
        }
    // Half a unit of the 5th decimal of a millimetre, plus double rounding of the mm <-> m products.
    EXPECT_LE(worst, 0.5e-5 * 1e-3 + 1e-12);
    EXPECT_GT(worst, 0.0);  // the comparison really went through the text
    std::filesystem::remove_all(dir);
    RecordProperty("missing_samples", int(missing));
}

INSTANTIATE_TEST_SUITE_P(SharedC3d, C3dToTrc,
                         ::testing::Values("cmu_02_05.c3d", "pig_movement_trial.c3d", "pig_static_trial.c3d"));
