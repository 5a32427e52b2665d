// `mimic retarget` refuses a performer lying down (issue 5: "a take that cannot be transferred ...
// ends with a message that says what is missing, exit status 2, and no half-written output
// folder"): the standing Plug-in Gait trial turned so that its body axis lies along the lab's x.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include <Eigen/Core>

#include "formats/capture_file.hpp"
#include "formats/marker_writers.hpp"
#include "tests/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using mimic::test::cli_path;
using mimic::test::run_command;

std::string quoted(const std::string& s) { return "'" + s + "'"; }

TEST(RetargetCli, PerformerLyingDownExits2AndLeavesNoFolder) {
    MIMIC_REQUIRE_FILE(source, mimic::test::data_file("mocap/pig_static_trial.c3d"));
    const fs::path parent = mimic::test::temp_dir("retarget_cli_lying");
    mimic::MarkerTake take = mimic::read_marker_file(source);
    Eigen::Matrix3d lie;  // z -> x: the performer lies along the lab's x axis
    lie << 0, 0, 1, 0, 1, 0, -1, 0, 0;
    for (std::size_t f = 0; f < take.frame_count(); ++f)
        for (std::size_t m = 0; m < take.marker_count(); ++m)
            if (take.visible(f, m)) take.at(f, m) = lie * take.at(f, m);
    const fs::path input = parent / "in" / "lying.trc";
    fs::create_directories(input.parent_path());
    mimic::write_trc(take, input.string());

    const fs::path out = parent / "out";
    std::string text;
    EXPECT_EQ(run_command(quoted(cli_path()) + " retarget " + quoted(input.string()) + " --robot hrp2 -o " + quoted(out.string()), &text),
              2);
    EXPECT_NE(text.find("lying.trc: "), std::string::npos) << text;
    EXPECT_NE(text.find("not upright"), std::string::npos) << text;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
    // Nothing beside the input folder: no output folder, no staging folder left behind.
    EXPECT_EQ(std::distance(fs::directory_iterator(parent), fs::directory_iterator()), 1) << "left something in " << parent;
}

}  // namespace
