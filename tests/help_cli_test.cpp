// Issue 16, item 6: help that is true. Every robot name the help offers works or says why not,
// retarget's help names its built-in stacks and tracking.csv, and every --markerset help points
// to the profile format.
#include <string>

#include <gtest/gtest.h>

#include "tests/test_support.hpp"

namespace {

using mimic::test::cli_path;
using mimic::test::quoted;
using mimic::test::run_command;

std::string help(const std::string& command) {
    std::string out;
    EXPECT_EQ(run_command(quoted(cli_path()) + " " + command + " --help", &out), 0) << out;
    return out;
}

TEST(CliHelp, RetargetNamesTheBuiltInStacksAndEveryFile) {
    const std::string text = help("retarget");
    for (const char* word : {"feet_fixed", "head_first", "thesis_8_levels", "character", "tracking.csv", "motion.json", "report.md",
                             "--overwrite", "docs/retarget.md"})
        EXPECT_NE(text.find(word), std::string::npos) << word << " in\n" << text;
}

TEST(CliHelp, EveryMarkersetHelpPointsToTheProfileFormat) {
    for (const char* command : {"inspect", "hn", "retarget", "batch", "validate-character", "synth-markers"})
        EXPECT_NE(help(command).find("docs/hn-model.md"), std::string::npos) << command;
}

// The help listed "hrp2, g1, h1" as built-in robots for batch, and `--robot g1` failed with a
// message about a map. Only hrp2 ships a URDF: the help now says so, and g1 says what to give.
TEST(CliHelp, BuiltInRobotsAreOnlyThoseThatWork) {
    const std::string batch = help("batch");
    EXPECT_EQ(batch.find("built-in name (hrp2, g1, h1) or a URDF (retarget)"), std::string::npos) << batch;
    EXPECT_NE(batch.find("retarget: built-in hrp2 or a URDF file"), std::string::npos) << batch;
    MIMIC_REQUIRE_FILE(take, mimic::test::data_file("mocap/pig_static_trial.c3d"));
    const std::string dir = mimic::test::temp_dir("help_cli_g1");
    std::string out;
    EXPECT_EQ(run_command(quoted(cli_path()) + " retarget " + quoted(take) + " --robot g1 -o " + quoted(dir + "/out"), &out),
              2);
    EXPECT_EQ(out, "mimic: error: g1: only the map is built in: the robot's URDF g1_29dof_rev_1_0.urdf is not shipped "
                   "with mimic; give that file as --robot (it gets the g1 map from its name)\n");
    // The hn job needs only the height, which the built-in map has: g1 works there.
    EXPECT_EQ(run_command(quoted(cli_path()) + " batch --do hn --robot g1 --quiet " + quoted(take) + " -o " + quoted(dir + "/hn"),
                          &out),
              0)
        << out;
    EXPECT_FALSE(mimic::test::slurp(dir + "/hn/pig_static_trial/hn.csv").empty());
}

}  // namespace
