// Helpers shared by the tests: where the real data lives, and skipping when it is absent.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace mimic::test {

// ../shared/data (or $MIMIC_DATA_DIR), without a trailing slash.
std::string data_dir();
// data_dir() + "/" + relative; empty when the file does not exist.
std::string data_file(const std::string& relative);
// The repository root.
std::string source_dir();
// Path of the built `mimic` command.
std::string cli_path();
// Debian's assimp-testmodels BVH folder.
std::string debian_bvh(const std::string& name);
// A fresh empty temporary directory, removed at process exit is not guaranteed.
std::string temp_dir(const std::string& tag);
// The whole content of a file (empty when it cannot be read).
std::string slurp(const std::string& path);
// Runs a shell command, returns its exit status and fills `output` with stdout+stderr.
int run_command(const std::string& command, std::string* output = nullptr);
// `text` in single quotes, for a shell command line (the test paths hold no quote).
std::string quoted(const std::string& text);
// A GoogleTest parameter name from a file path: its stem, with every character that is not a
// letter or a digit turned into '_'.
std::string test_name_of_file(const std::string& path);
// The names in a folder, sorted.
std::vector<std::string> folder_entries(const std::string& dir);

// The shared marker takes (under data_file()) with the built-in marker set each is labelled in.
struct SharedTake {
    const char* file;
    const char* marker_set;
};
inline constexpr SharedTake kSharedMarkerTakes[] = {{"mocap/cmu_02_05.c3d", "cmu41"},
                                                    {"mocap/pig_movement_trial.c3d", "plug_in_gait"},
                                                    {"mocap/pig_static_trial.c3d", "plug_in_gait"},
                                                    {"mocap/opensim_subject01_walk1.trc", "opensim_tutorial"}};

}  // namespace mimic::test

// Skips the current test with a clear message when a data file is missing.
#define MIMIC_REQUIRE_FILE(var, path)                                                        \
    const std::string var = (path);                                                          \
    if (var.empty() || !std::ifstream(var).good())                                           \
    GTEST_SKIP() << "test data missing: " << #path << " (expected under ../shared/data or " \
                 << "/usr/share/assimp/models/BVH; install assimp-testmodels)"
