// The batch engine on real takes with the hn job, and on small jobs that fail on purpose: rows in
// take order and identical whatever the thread count or shard split, failures isolated to their
// row, folders complete or absent, --resume redoing only what is missing.
#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <new>
#include <stdexcept>

#include <gtest/gtest.h>

#include "src/batch/batch_engine.hpp"
#include "src/batch/hn_job.hpp"
#include "tests/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mimic::batch;

// Every file under `dir`, relative path -> content.
std::map<std::string, std::string> tree(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = mimic::test::slurp(e.path().string());
    return files;
}

std::vector<std::string> lines(const std::vector<TakeRow>& rows, const BatchJob& job) {
    std::vector<std::string> out;
    for (const auto& r : rows) out.push_back(summary_line(r, job.columns.size()));
    return out;
}

bool any_leftover(const fs::path& dir) {
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string n = e.path().filename().string();
        if (n.find(".partial-") != std::string::npos || n.find(".old-") != std::string::npos) return true;
    }
    return false;
}

std::vector<Take> shared_takes(const BatchJob& job) {
    const std::string cmu = mimic::test::data_file("mocap/cmu_02_05.c3d");
    if (cmu.empty()) return {};
    return collect_takes({fs::path(cmu).parent_path().string()}, job.accepts);
}

TEST(BatchEngineHn, SharedTakesSameRowsAndFilesWithOneOrTwoThreads) {
    const BatchJob job = make_hn_job({});
    const auto takes = shared_takes(job);
    if (takes.size() != 5) GTEST_SKIP() << "test data missing: ../shared/data/mocap";
    const fs::path root = mimic::test::temp_dir("batch_engine_hn");
    BatchOptions one{root / "one", 1, false, {}}, two{root / "two", 2, false, {}};
    const auto rows1 = run_batch(takes, job, one), rows2 = run_batch(takes, job, two);

    ASSERT_EQ(rows1.size(), 5u);
    EXPECT_EQ(lines(rows1, job), lines(rows2, job));
    const std::vector<std::string> status{"ok", "failed", "ok", "ok", "ok"};
    const std::vector<std::size_t> frames{1854, 0, 151, 323, 498};
    for (std::size_t i = 0; i < rows1.size(); ++i) {
        EXPECT_EQ(rows1[i].index, i);
        EXPECT_EQ(rows1[i].status, status[i]) << rows1[i].input << ": " << rows1[i].outcome.message;
        EXPECT_EQ(rows1[i].outcome.frames, frames[i]) << rows1[i].input;
    }
    EXPECT_EQ(rows1[0].outcome.values[0], "cmu41");
    EXPECT_NEAR(rows1[0].outcome.seconds, 1853.0 / 120.0, 1e-9);
    EXPECT_EQ(rows1[3].outcome.values[0], "plug_in_gait");
    // The failing take says which file and which HN element lacks markers; its folder is absent.
    EXPECT_EQ(rows1[1].outcome.message.find(takes[1].input + ": "), 0u) << rows1[1].outcome.message;
    EXPECT_NE(rows1[1].outcome.message.find("left_arm_normal"), std::string::npos) << rows1[1].outcome.message;
    EXPECT_TRUE(rows1[1].output.empty());
    EXPECT_FALSE(fs::exists(one.out_dir / takes[1].name));

    const auto files1 = tree(one.out_dir), files2 = tree(two.out_dir);
    EXPECT_EQ(files1, files2);
    EXPECT_EQ(files1.size(), 4u * 3u);  // hn.csv, hn.json, batch.json per finished take
    EXPECT_EQ(std::count(files1.at("cmu_02_05/hn.csv").begin(), files1.at("cmu_02_05/hn.csv").end(), '\n'), 1855);
    EXPECT_FALSE(any_leftover(one.out_dir));
    EXPECT_FALSE(any_leftover(two.out_dir));
    fs::remove_all(root);
}

TEST(BatchEngineHn, UnionOfTwoShardsIsTheWholeBatch) {
    const BatchJob job = make_hn_job({});
    const auto takes = shared_takes(job);
    if (takes.size() != 5) GTEST_SKIP() << "test data missing: ../shared/data/mocap";
    const fs::path root = mimic::test::temp_dir("batch_engine_shards");
    const auto whole = run_batch(takes, job, {root / "whole", 2, false, {}});
    std::vector<TakeRow> merged;
    for (std::size_t i = 0; i < 2; ++i) {
        const Shard s{i, 2};
        const auto part = run_batch(shard_takes(takes, s), job, {root / "sharded", 1, false, s});
        merged.insert(merged.end(), part.begin(), part.end());
    }
    std::sort(merged.begin(), merged.end(), [](const TakeRow& a, const TakeRow& b) { return a.index < b.index; });
    EXPECT_EQ(lines(merged, job), lines(whole, job));
    EXPECT_EQ(tree(root / "sharded"), tree(root / "whole"));
    fs::remove_all(root);
}

// A job over fake inputs "a".."e" that fails in every way a take can.
BatchJob failing_job(std::atomic<int>* calls) {
    BatchJob job;
    job.name = "test";
    job.columns = {"letter"};
    job.accepts = [](const fs::path&) { return true; };
    job.run = [calls](const std::string& input, const fs::path& folder) {
        ++*calls;
        std::ofstream(folder / "out.txt") << input << "\n";  // a file written before the failure
        if (input == "b") throw std::bad_alloc();
        if (input == "c") throw 42;
        if (input == "d") throw std::runtime_error("d: no arm markers");
        if (input == "e") {
            std::vector<int> v;
            (void)v.at(3);  // std::out_of_range, a bug rather than bad input
        }
        return TakeOutcome{10, 0.5, "", {input}};
    };
    return job;
}

std::vector<Take> letters() {
    std::vector<Take> t;
    for (const char* s : {"a", "b", "c", "d", "e", "f"}) t.push_back({t.size(), s, std::string("take_") + s});
    return t;
}

TEST(BatchEngine, EachFailureStaysInItsRowAndLeavesNoFolder) {
    std::atomic<int> calls{0};
    const BatchJob job = failing_job(&calls);
    const fs::path root = mimic::test::temp_dir("batch_engine_fail");
    const auto rows = run_batch(letters(), job, {root, 2, false, {}});
    EXPECT_EQ(calls.load(), 6);
    const std::vector<std::string> expected{
        "0,a,take_a,ok,10,0.500,,a",
        "1,b,,failed,,,b: out of memory,",
        "2,c,,failed,,,c: failed with an unknown exception,",
        "3,d,,failed,,,d: no arm markers,",
        "4,e,,failed,,," + std::string(rows[4].outcome.message) + ",",
        "5,f,take_f,ok,10,0.500,,f",
    };
    EXPECT_EQ(lines(rows, job), expected);
    EXPECT_EQ(rows[4].outcome.message.find("e: "), 0u) << rows[4].outcome.message;
    EXPECT_NE(rows[4].outcome.message.find("vector"), std::string::npos) << rows[4].outcome.message;
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(root)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"take_a", "take_f"}));
    EXPECT_EQ(mimic::test::slurp((root / "take_f" / "out.txt").string()), "f\n");
    fs::remove_all(root);
}

TEST(BatchEngine, ResumeRedoesOnlyMissingOrFailedTakesAndGivesTheSameRows) {
    std::atomic<int> calls{0};
    const BatchJob job = failing_job(&calls);
    const fs::path root = mimic::test::temp_dir("batch_engine_resume");
    const auto first = run_batch(letters(), job, {root, 2, false, {}});
    fs::remove_all(root / "take_a");
    fs::create_directories(root / "take_f.partial-999999-3");  // as a killed run leaves it
    std::ofstream(root / "take_f.partial-999999-3" / "out.txt") << "half";
    calls = 0;
    const auto again = run_batch(letters(), job, {root, 2, true, {}});
    EXPECT_EQ(calls.load(), 5);  // a (missing) and the four failed ones; f kept
    EXPECT_EQ(lines(again, job), lines(first, job));
    EXPECT_FALSE(again[0].resumed);
    EXPECT_TRUE(again[5].resumed);
    EXPECT_FALSE(any_leftover(root));
    // A folder without this job's record (made by hand or by another job) is redone.
    std::ofstream(root / "take_f" / kTakeRecordFile) << "{\"job\": \"other\"}";
    calls = 0;
    run_batch(letters(), job, {root, 1, true, {}});
    EXPECT_EQ(calls.load(), 5);
    EXPECT_NE(mimic::test::slurp((root / "take_f" / kTakeRecordFile).string()).find("\"test\""), std::string::npos);
    // Other options (the job's config) redo every take.
    BatchJob changed = job;
    changed.config = "other options";
    calls = 0;
    run_batch(letters(), changed, {root, 1, true, {}});
    EXPECT_EQ(calls.load(), 6);
    fs::remove_all(root);
}

}  // namespace
