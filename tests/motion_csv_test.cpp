// motion.csv (DESIGN.md layout): what the writer writes the reader gives back to 9 significant
// digits, line endings of either kind are read, and a damaged file is refused with the line that
// is wrong, never returned with a NaN in it.
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

#include "formats/format_error.hpp"
#include "formats/motion_csv.hpp"
#include "tests/test_support.hpp"

namespace {

using mimic::FormatError;
using mimic::parse_motion_csv;
using mimic::RobotMotion;

const std::string kHeader = "time,base_x,base_y,base_z,base_qw,base_qx,base_qy,base_qz,RLEG_JOINT0,RLEG_JOINT1\n";

std::string refusal(const std::string& text) {
    try {
        parse_motion_csv(text, "m.csv");
    } catch (const FormatError& e) {
        return e.what();
    }
    return "accepted";
}

TEST(MotionCsv, WrittenMotionReadsBackTo9Digits) {
    RobotMotion m;
    m.robot = "hrp2";
    m.rate_hz = 120.0;
    m.joint_names = {"RLEG_JOINT0", "RLEG_JOINT1"};
    m.q.resize(9, 3);
    for (int f = 0; f < 3; ++f) {
        m.times.push_back(f / 120.0);
        m.q.col(f) << 0.01 * f, -0.002, 0.6487, 1, 0, 0, 0, 0.123456789 * f, -0.0523 + 1e-4 * f;
    }
    const std::string path = (std::filesystem::path(mimic::test::temp_dir("motion_csv")) / "motion.csv").string();
    mimic::write_motion_csv(m, path);
    const RobotMotion back = mimic::read_motion_csv(path);
    EXPECT_EQ(back.joint_names, m.joint_names);
    ASSERT_EQ(back.frame_count(), 3u);
    ASSERT_EQ(back.q.rows(), 9);
    EXPECT_NEAR(back.rate_hz, 120.0, 1e-6);
    EXPECT_LE((back.q - m.q).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_DOUBLE_EQ(back.q(7, 2), 0.246913578);

    m.q(8, 1) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(mimic::write_motion_csv(m, path), FormatError);
    EXPECT_EQ(mimic::read_motion_csv(path).q(8, 1), back.q(8, 1)) << "a refused write left the old file whole";
}

TEST(MotionCsv, CrLfAndBlankLinesAreRead) {
    const RobotMotion m = parse_motion_csv(kHeader + "0,0,0,0.6,1,0,0,0,0.1,0.2\r\n\r\n0.01,0,0,0.6,1,0,0,0,0.3,0.4\r\n", "m.csv");
    ASSERT_EQ(m.frame_count(), 2u);
    EXPECT_DOUBLE_EQ(m.q(8, 1), 0.4);
    EXPECT_NEAR(m.rate_hz, 100.0, 1e-9);
}

TEST(MotionCsv, DamagedFilesNameTheLine) {
    EXPECT_EQ(refusal(""), "m.csv: empty file: expected a header line");
    EXPECT_NE(refusal("time,x\n").find("line 1: expected the columns"), std::string::npos);
    EXPECT_NE(refusal(kHeader + "0,0,0,0.6,1,0,0,0,0.1\n").find("line 2: 9 values, expected 10"), std::string::npos);
    EXPECT_NE(refusal(kHeader + "0,0,0,0.6,1,0,0,0,0.1,0.2\n0,0,0,0.6,1,0,0,0,nan,0.2\n").find("line 3: 'nan' is not a number"),
              std::string::npos)
        << refusal(kHeader + "0,0,0,0.6,1,0,0,0,nan,0.2\n");
    EXPECT_NE(refusal(kHeader + "0,0,0,0.6,1,0,0,0,0.1,0.2,7\n").find("line 2: more than 10 values"), std::string::npos);
    // Truncated in the middle of a line: the last line is short.
    EXPECT_NE(refusal(kHeader + "0,0,0,0.6,1,0,0,0,0.1,0.2\n0.01,0,0,0.").find("line 3: 4 values, expected 10"), std::string::npos);
}

}  // namespace
