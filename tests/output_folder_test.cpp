// Issue 16, item 1: a user's file is never lost. Every command that writes a folder (retarget,
// validate-character, batch) replaces only its own earlier output; any other non-empty folder is
// refused with exit status 2 before any work, unless --overwrite, and the message says so.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "formats/format_error.hpp"
#include "formats/output_folder.hpp"
#include "tests/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using mimic::test::cli_path;
using mimic::test::quoted;
using mimic::test::run_command;
using mimic::test::slurp;

std::vector<std::string> entries(const fs::path& dir) { return mimic::test::folder_entries(dir.string()); }

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

const char* const kNotes = "lab notes: subject 3 wore the spare suit\n";

// The rule itself, on folders made by hand.
TEST(OutputFolder, ClaimsAbsentEmptyAndOwnFoldersAndRefusesOthers) {
    const fs::path root = mimic::test::temp_dir("output_folder_claim");
    const auto& kind = mimic::retarget_output_kind();
    EXPECT_EQ(mimic::claim_output_folder(root / "absent", kind, false).note, "");
    fs::create_directories(root / "empty");
    EXPECT_EQ(mimic::claim_output_folder(root / "empty", kind, false).note, "");

    const fs::path own = root / "own";
    fs::create_directories(own);
    write_text(own / "motion.json", R"({"provenance": {"mimic_version": "0.1.0", "input": "take.c3d"}})");
    write_text(own / "motion.csv", "time\n");
    const auto claim = mimic::claim_output_folder(own, kind, false);
    EXPECT_TRUE(claim.earlier_output);
    EXPECT_EQ(claim.note, "replacing the earlier mimic retarget output in " + own.string());

    // motion.json without mimic's provenance is someone else's file.
    const fs::path foreign = root / "foreign";
    fs::create_directories(foreign);
    write_text(foreign / "motion.json", R"({"frames": 3})");
    try {
        mimic::claim_output_folder(foreign, kind, false);
        ADD_FAILURE() << "claimed " << foreign;
    } catch (const mimic::FormatError& e) {
        EXPECT_EQ(std::string(e.what()),
                  foreign.string() + ": not an earlier mimic retarget output (no motion.json with mimic's provenance) "
                                     "and holds motion.json: refused so as not to delete them; choose another folder, "
                                     "or give --overwrite to replace the folder and everything in it");
    }
    const auto forced = mimic::claim_output_folder(foreign, kind, true);
    EXPECT_FALSE(forced.earlier_output);
    EXPECT_EQ(forced.note, "--overwrite: replace the folder and everything in it (" + foreign.string() + " held motion.json)");

    write_text(root / "a_file", "x");
    EXPECT_THROW(mimic::claim_output_folder(root / "a_file", kind, true), mimic::FormatError);
    fs::remove_all(root);
}

// mimic retarget: a user's notes.txt in the output folder survives a refused run, an earlier
// output is replaced with a line that says so, and --overwrite replaces the folder and says what
// it held.
TEST(OutputFolder, RetargetNeverDeletesAUsersFile) {
    MIMIC_REQUIRE_FILE(take, mimic::test::data_file("mocap/pig_static_trial.c3d"));
    const fs::path root = mimic::test::temp_dir("output_folder_retarget");
    const fs::path out = root / "static";
    fs::create_directories(out);
    write_text(out / "notes.txt", kNotes);
    const std::string command = quoted(cli_path()) + " retarget " + quoted(take) + " --robot hrp2 -o " + quoted(out.string());
    std::string text;
    ASSERT_EQ(run_command(command, &text), 2) << text;
    EXPECT_EQ(text, "mimic: error: " + out.string() +
                        ": not an earlier mimic retarget output (no motion.json with mimic's provenance) and holds "
                        "notes.txt (not written by mimic retarget): refused so as not to delete them; choose another "
                        "folder, or give --overwrite to replace the folder and everything in it\n");
    EXPECT_EQ(entries(root), std::vector<std::string>{"static"}) << "no staging folder left";
    EXPECT_EQ(entries(out), std::vector<std::string>{"notes.txt"});
    EXPECT_EQ(slurp((out / "notes.txt").string()), kNotes);

    // A fresh folder, then the same command again: the earlier output is replaced, and said so.
    fs::remove(out / "notes.txt");
    ASSERT_EQ(run_command(command, &text), 0) << text;
    EXPECT_EQ(text.find("replacing"), std::string::npos) << text;
    ASSERT_EQ(run_command(command, &text), 0) << text;
    EXPECT_NE(text.find("mimic retarget: replacing the earlier mimic retarget output in " + out.string() + "\n"),
              std::string::npos) << text;

    // The user's file put into an earlier output is still theirs.
    write_text(out / "notes.txt", kNotes);
    ASSERT_EQ(run_command(command, &text), 2) << text;
    EXPECT_NE(text.find(out.string() + ": an earlier mimic retarget output that also holds notes.txt (not written by "
                                       "mimic retarget): refused"),
              std::string::npos) << text;
    EXPECT_EQ(slurp((out / "notes.txt").string()), kNotes);
    EXPECT_TRUE(fs::exists(out / "motion.json"));

    ASSERT_EQ(run_command(command + " --overwrite", &text), 0) << text;
    EXPECT_NE(text.find("mimic retarget: --overwrite: replace the folder and everything in it (" + out.string() +
                        " held notes.txt (not written by mimic retarget))\n"),
              std::string::npos) << text;
    EXPECT_FALSE(fs::exists(out / "notes.txt"));
    EXPECT_EQ(entries(out), (std::vector<std::string>{"metrics.json", "motion.csv", "motion.json", "report.md",
                                                      "targets.csv", "tracking.csv"}));
    fs::remove_all(root);
}

// mimic validate-character: the same rule, recognised by its validation.json.
TEST(OutputFolder, ValidateCharacterNeverDeletesAUsersFile) {
    MIMIC_REQUIRE_FILE(take, mimic::test::debian_bvh("01_01.bvh"));
    const fs::path root = mimic::test::temp_dir("output_folder_validation");
    const fs::path out = root / "validation";
    fs::create_directories(out / "plots");
    write_text(out / "plots" / "figure.svg", "<svg/>");
    const std::string command =
        quoted(cli_path()) + " validate-character " + quoted(take) + " --frames 120 -o " + quoted(out.string());
    std::string text;
    ASSERT_EQ(run_command(command, &text), 2) << text;
    EXPECT_EQ(text, "mimic: error: " + out.string() +
                        ": not an earlier mimic validate-character output (no validation.json) and holds plots/ (not "
                        "written by mimic validate-character): refused so as not to delete them; choose another "
                        "folder, or give --overwrite to replace the folder and everything in it\n");
    EXPECT_EQ(slurp((out / "plots" / "figure.svg").string()), "<svg/>");
    EXPECT_EQ(entries(root), std::vector<std::string>{"validation"});

    fs::remove_all(out / "plots");
    ASSERT_EQ(run_command(command, &text), 0) << text;
    EXPECT_EQ(entries(out),
              (std::vector<std::string>{"markers.trc", "original", "proportioned", "validation.json", "validation.md"}));
    ASSERT_EQ(run_command(command, &text), 0) << text;
    EXPECT_NE(text.find("validate-character: replacing the earlier mimic validate-character output in " + out.string()),
              std::string::npos) << text;
    // A file inside a run folder makes that folder the user's too.
    write_text(out / "original" / "notes.txt", kNotes);
    write_text(out / "notes.txt", kNotes);
    ASSERT_EQ(run_command(command, &text), 2) << text;
    EXPECT_NE(text.find("an earlier mimic validate-character output that also holds notes.txt, original/ (not written "
                        "by mimic validate-character)"),
              std::string::npos) << text;
    EXPECT_EQ(slurp((out / "original" / "notes.txt").string()), kNotes);
    fs::remove_all(root);
}

// mimic batch: a folder holding a user's file is refused; --overwrite writes beside it and keeps
// it (batch replaces only a take's folder of the same name and the summary); a batch's own folder,
// also the half of a killed run (take folders with their batch.json, no summary yet), is written
// into and --resume keeps its takes.
TEST(OutputFolder, BatchNeverDeletesAUsersFileAndResumesItsOwnOutput) {
    MIMIC_REQUIRE_FILE(walk, mimic::test::data_file("mocap/opensim_subject01_walk1.trc"));
    const fs::path root = mimic::test::temp_dir("output_folder_batch");
    const fs::path out = root / "out";
    fs::create_directories(out);
    write_text(out / "notes.txt", kNotes);
    const std::string command = quoted(cli_path()) + " batch --do hn " + quoted(walk) + " -o " + quoted(out.string());
    std::string text;
    ASSERT_EQ(run_command(command, &text), 2) << text;
    EXPECT_EQ(text, "mimic: error: " + out.string() +
                        ": not an earlier mimic batch output (no summary.csv, or a take folder with its batch.json) "
                        "and holds notes.txt (not written by mimic batch): refused so as not to delete them; choose "
                        "another folder, or give --overwrite to write into it: a take's folder of the same name and "
                        "the summary are replaced, the other entries kept\n");
    EXPECT_EQ(entries(out), std::vector<std::string>{"notes.txt"});

    ASSERT_EQ(run_command(command + " --overwrite", &text), 0) << text;
    EXPECT_NE(text.find("mimic batch: --overwrite: write into it"), std::string::npos) << text;
    EXPECT_EQ(entries(out), (std::vector<std::string>{"notes.txt", "opensim_subject01_walk1", "summary.csv"}));
    EXPECT_EQ(slurp((out / "notes.txt").string()), kNotes);

    // Its own output, without the user's file: run again, then resume.
    fs::remove(out / "notes.txt");
    ASSERT_EQ(run_command(command, &text), 0) << text;
    EXPECT_NE(text.find("mimic batch: replacing the earlier mimic batch output in " + out.string()), std::string::npos)
        << text;
    ASSERT_EQ(run_command(command + " --resume", &text), 0) << text;
    EXPECT_NE(text.find("1 ok (1 kept from an earlier run), 0 failed"), std::string::npos) << text;
    EXPECT_EQ(text.find("replacing"), std::string::npos) << text;
    // A killed run leaves no summary: its take folders (with batch.json) still make it batch's.
    fs::remove(out / "summary.csv");
    ASSERT_EQ(run_command(command + " --resume", &text), 0) << text;
    EXPECT_NE(text.find("1 ok (1 kept from an earlier run), 0 failed"), std::string::npos) << text;
    // A folder of the user's named like nothing batch writes is refused, and kept.
    fs::create_directories(out / "raw");
    write_text(out / "raw" / "take.c3d", "C3D");
    ASSERT_EQ(run_command(command + " --resume", &text), 2) << text;
    EXPECT_NE(text.find(out.string() + ": an earlier mimic batch output that also holds raw/ (not written by mimic batch)"),
              std::string::npos) << text;
    EXPECT_EQ(slurp((out / "raw" / "take.c3d").string()), "C3D");
    fs::remove_all(root);
}

}  // namespace
