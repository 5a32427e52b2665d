// The output-folder contract of retarget and batch: a folder under its final name is complete.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "formats/staged_directory.hpp"
#include "tests/test_support.hpp"

namespace {

namespace fs = std::filesystem;

std::vector<std::string> entries(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(StagedDirectory, CommitMovesTheWholeFolderInPlace) {
    const fs::path root = mimic::test::temp_dir("staged_commit");
    const fs::path out = root / "take01";
    {
        mimic::StagedDirectory staged(out);
        write_text(staged.file("motion.csv"), "time\n0\n");
        write_text(staged.file("metrics.json"), "{}");
        EXPECT_FALSE(fs::exists(out)) << "nothing under the final name before commit";
        staged.commit();
    }
    EXPECT_EQ(entries(root), std::vector<std::string>{"take01"});
    EXPECT_EQ(entries(out), (std::vector<std::string>{"metrics.json", "motion.csv"}));
    EXPECT_EQ(mimic::test::slurp(out / "motion.csv"), "time\n0\n");
}

TEST(StagedDirectory, AbandonedStagingLeavesNothing) {
    const fs::path root = mimic::test::temp_dir("staged_abandon");
    try {
        mimic::StagedDirectory staged(root / "take01");
        write_text(staged.file("motion.csv"), "half");
        throw std::runtime_error("frame 17: solver failed");
    } catch (const std::runtime_error&) {
    }
    EXPECT_TRUE(entries(root).empty());
}

TEST(StagedDirectory, CommitReplacesAnEarlierOutputWholly) {
    const fs::path root = mimic::test::temp_dir("staged_replace");
    const fs::path out = root / "take01";
    fs::create_directories(out);
    write_text((out / "old_only.txt").string(), "old");
    write_text((out / "motion.csv").string(), "old");
    mimic::StagedDirectory staged(out);
    write_text(staged.file("motion.csv"), "new");
    staged.commit();
    EXPECT_EQ(entries(out), std::vector<std::string>{"motion.csv"});
    EXPECT_EQ(mimic::test::slurp(out / "motion.csv"), "new");
    EXPECT_EQ(entries(root), std::vector<std::string>{"take01"});
}

TEST(StagedDirectory, ThreadsGetDistinctStagingFolders) {
    const fs::path root = mimic::test::temp_dir("staged_threads");
    std::vector<std::thread> threads;
    std::vector<std::string> staging(8);
    for (int i = 0; i < 8; ++i)
        threads.emplace_back([&, i] {
            mimic::StagedDirectory staged(root / "same_name");
            staging[static_cast<std::size_t>(i)] = staged.staging().string();
        });
    for (auto& t : threads) t.join();
    EXPECT_EQ(std::set<std::string>(staging.begin(), staging.end()).size(), 8U);
    EXPECT_TRUE(entries(root).empty());
}

TEST(StagedDirectory, AFileInTheWayIsRefusedWithItsName) {
    const fs::path root = mimic::test::temp_dir("staged_file");
    write_text((root / "take01").string(), "not a folder");
    mimic::StagedDirectory staged(root / "take01");
    try {
        staged.commit();
        FAIL() << "commit over a file must fail";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("take01"), std::string::npos) << e.what();
    }
    EXPECT_EQ(mimic::test::slurp(root / "take01"), "not a folder");
}

}  // namespace
