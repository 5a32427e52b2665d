// The plan of a batch, before any take runs: --shard parsing, the sorted take list and its
// output names, the summary line and the progress line.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "src/batch/batch_engine.hpp"
#include "src/batch/batch_progress.hpp"
#include "src/batch/shard.hpp"
#include "src/batch/take_list.hpp"
#include "src/batch/take_row.hpp"
#include "tests/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mimic::batch;

std::string shard_error(const std::string& text) {
    try {
        parse_shard(text);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

TEST(BatchShard, ParsesZeroBasedIndexOverCount) {
    const Shard s = parse_shard("1/3");
    EXPECT_EQ(s.index, 1u);
    EXPECT_EQ(s.count, 3u);
    EXPECT_FALSE(s.owns(0));
    EXPECT_TRUE(s.owns(1));
    EXPECT_TRUE(s.owns(4));
    EXPECT_FALSE(s.owns(5));
    EXPECT_TRUE(parse_shard("0/1").whole());
    EXPECT_EQ(summary_file_name(parse_shard("0/1")), "summary.csv");
    EXPECT_EQ(summary_file_name(s), "summary.shard-1-of-3.csv");
}

TEST(BatchShard, RefusesWithAMessageSayingWhy) {
    EXPECT_EQ(shard_error("2/2"), "--shard 2/2: index 2 must be below the count 2 (shards are 0-based: 0 to 1)");
    EXPECT_EQ(shard_error("0/0"), "--shard 0/0: the shard count N must be at least 1");
    for (const char* bad : {"", "1", "1/", "/2", "a/2", "1/2x", "-1/2", "1.5/3", "1 /2", "+1/2", "1/2/3",
                            "99999999999999999999999/2"})
        EXPECT_EQ(shard_error(bad), "--shard " + std::string(bad) +
                                        ": expected I/N with whole numbers, e.g. 0/4 (shards are 0-based)")
            << bad;
}

TEST(BatchTakeList, OutputNamesTellApartSameStemsByFolderThenExtension) {
    const std::vector<fs::path> files{"/d/a/s01/walk.c3d", "/d/a/s02/walk.c3d", "/d/b/run.trc",
                                      "/d/x/s01/jump.c3d", "/d/y/s01/jump.c3d", "/d/z/take.c3d",
                                      "/d/z/take.trc",     "/d/z/summary.csv.c3d", "/d/q/s01_walk.trc"};
    const auto names = output_names(files);
    EXPECT_EQ(names, (std::vector<std::string>{"s01_walk", "s02_walk", "run", "x_s01_jump", "y_s01_jump",
                                               "take_c3d", "take_trc", "summary.csv-2", "s01_walk-2"}));
}

TEST(BatchTakeList, FolderOfRealTakesIsSortedAndDeduplicated) {
    MIMIC_REQUIRE_FILE(cmu, mimic::test::data_file("mocap/cmu_02_05.c3d"));
    const std::string mocap = fs::path(cmu).parent_path().string();
    const auto marker_files = [](const fs::path& f) { return f.extension() == ".c3d" || f.extension() == ".trc"; };
    // The folder, and one of its files named again: five takes, in path order.
    const auto takes = collect_takes({mocap, cmu}, marker_files);
    ASSERT_EQ(takes.size(), 5u);
    const std::vector<std::string> expected{"cmu_02_05", "opensim_blanks_for_missing", "opensim_subject01_walk1",
                                            "pig_movement_trial", "pig_static_trial"};
    for (std::size_t i = 0; i < takes.size(); ++i) {
        EXPECT_EQ(takes[i].index, i);
        EXPECT_EQ(takes[i].name, expected[i]);
        EXPECT_EQ(fs::path(takes[i].input).stem(), expected[i]);
    }
    // Shards 0/2 and 1/2 split the list and together make it whole.
    const auto even = shard_takes(takes, parse_shard("0/2")), odd = shard_takes(takes, parse_shard("1/2"));
    ASSERT_EQ(even.size(), 3u);
    ASSERT_EQ(odd.size(), 2u);
    EXPECT_EQ(even[1].name, "opensim_subject01_walk1");
    EXPECT_EQ(odd[1].name, "pig_movement_trial");
    EXPECT_EQ(odd[1].index, 3u);
    EXPECT_EQ(even[2].index, 4u);

    EXPECT_THROW(collect_takes({mocap + "/no_such_take.c3d"}, marker_files), std::invalid_argument);
}

TEST(BatchTakeList, SkipsTheOutputFolderInsideAnInputFolder) {
    const fs::path root = mimic::test::temp_dir("batch_exclude");
    fs::create_directories(root / "out" / "old_take");
    std::ofstream(root / "a.trc") << "x";
    std::ofstream(root / "out" / "old_take" / "a.trc") << "x";
    const auto any = [](const fs::path&) { return true; };
    EXPECT_EQ(collect_takes({root.string()}, any).size(), 2u);
    const auto takes = collect_takes({root.string()}, any, root / "out");
    ASSERT_EQ(takes.size(), 1u);
    EXPECT_EQ(takes[0].name, "a");
    fs::remove_all(root);
}

TEST(BatchSummary, LineQuotesCommasAndKeepsOneLine) {
    TakeRow row;
    row.index = 7;
    row.input = "caps/a,b.trc";
    row.status = "failed";
    row.outcome.message = "caps/a,b.trc: marker \"RFHD\" missing\nsecond line";
    EXPECT_EQ(summary_line(row, 2), "7,\"caps/a,b.trc\",,failed,,,\"caps/a,b.trc: marker \"\"RFHD\"\" missing second line\",,");
    row.status = "ok";
    row.output = "a_b";
    row.outcome = TakeOutcome{1854, 15.441666, "", {"cmu41", "1.0000"}};
    EXPECT_EQ(summary_line(row, 2), "7,\"caps/a,b.trc\",a_b,ok,1854,15.442,,cmu41,1.0000");
}

TEST(BatchProgress, LineShowsRatesAndTimeLeft) {
    ProgressState s;
    s.total = 20;
    s.done = 7;
    s.kept = 2;
    s.frames = 9000;
    s.elapsed_s = 2.0;
    s.failed = 1;
    // 5 takes run in 2 s: 2.5 takes/s, 13 left -> 5.2 s.
    EXPECT_EQ(progress_line(s, 10), "[###.......] 7/20 takes  2.50 takes/s  4500 frames/s  0:05 left  1 failed");
    s.done = s.kept = 2;
    s.frames = 0;
    s.failed = 0;
    EXPECT_EQ(progress_line(s, 0), "2/20 takes  0.00 takes/s  0 frames/s  --:-- left");
}

TEST(BatchProgress, LogModeWritesPlainLinesAndTerminalModeRedraws) {
    std::ostringstream log, tty, quiet;
    {
        BatchProgress p(log, BatchProgress::Mode::log, 3, /*log_interval_s=*/3600.0);
        p.take_done(100);
        p.take_failed("x.trc: no arm markers");
        p.take_kept();
        p.finish();
        EXPECT_EQ(p.state().done, 3u);
        EXPECT_EQ(p.state().frames, 100u);
    }
    // No carriage return: the failure, then (the interval not reached) only the final line.
    const std::string l = log.str();
    EXPECT_EQ(l.find('\r'), std::string::npos) << l;
    EXPECT_EQ(l.find("mimic batch: failed: x.trc: no arm markers\nmimic batch: 3/3 takes  "), 0u) << l;
    EXPECT_NE(l.find(" 0:00 left  1 failed\n"), std::string::npos) << l;
    EXPECT_EQ(std::count(l.begin(), l.end(), '\n'), 2);
    {
        BatchProgress p(tty, BatchProgress::Mode::terminal, 2);
        p.take_done(10);
        p.take_done(10);
    }
    const std::string t = tty.str();
    EXPECT_EQ(t.find("\r\033[K[############............] 1/2 takes"), 0u) << t;
    EXPECT_NE(t.find("\r\033[K[########################] 2/2 takes"), std::string::npos) << t;
    EXPECT_EQ(t.back(), '\n');
    {
        BatchProgress p(quiet, BatchProgress::Mode::quiet, 1);
        p.take_failed("y: z");
    }
    EXPECT_EQ(quiet.str(), "");
}

TEST(BatchEngine, RemovesOnlyTheLeftoversOfTheTakeAsked) {
    const fs::path root = mimic::test::temp_dir("batch_leftovers");
    for (const char* d : {"walk", "walk.partial-123-0", "walk.old-9-4", "walk.partial-x", "walk2.partial-1-1",
                          "run.partial-5-5", "a.partial-1-1.partial-2-2", "a.partial-1-1"})
        fs::create_directories(root / d);
    std::ofstream(root / "summary.csv.tmp-77-0") << "half";
    std::ofstream(root / "summary.shard-0-of-2.csv.tmp-77-1") << "another shard's";
    remove_leftovers(root, {"walk", "a.partial-1-1", "summary.csv"});
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(root)) left.push_back(e.path().filename().string());
    std::sort(left.begin(), left.end());
    EXPECT_EQ(left, (std::vector<std::string>{"a.partial-1-1", "run.partial-5-5", "summary.shard-0-of-2.csv.tmp-77-1",
                                              "walk", "walk.partial-x", "walk2.partial-1-1"}));
    fs::remove_all(root);
}

}  // namespace
