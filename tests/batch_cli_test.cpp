// `mimic batch` end to end on 30 real takes (the shared ones, turned copies, a BVH the hn job
// refuses): exit status, summary.csv, identical output for --jobs 1 and 2 and for two shards,
// a batch killed with SIGKILL and finished with --resume, and refused command lines.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/batch_takes.hpp"
#include "tests/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using mimic::test::cli_path;
using mimic::test::run_command;
using mimic::test::slurp;

std::string quoted(const std::string& s) { return "'" + s + "'"; }

std::map<std::string, std::string> tree(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = slurp(e.path().string());
    return files;
}

std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

std::size_t index_of(const std::string& row) { return std::stoul(row.substr(0, row.find(','))); }

// 30 inputs: the shared folder (5 takes, one of them fails), 4 turned copies of the CMU take,
// 20 of the OpenSim walk, and a Debian BVH named directly (not a marker file: fails).
struct Dataset {
    fs::path root;
    std::string args;  // the INPUT arguments, quoted
    bool ok = false;
};

Dataset make_dataset(const std::string& tag) {
    Dataset d;
    const std::string cmu = mimic::test::data_file("mocap/cmu_02_05.c3d");
    const std::string walk = mimic::test::data_file("mocap/opensim_subject01_walk1.trc");
    const std::string bvh = mimic::test::debian_bvh("01_01.bvh");
    if (cmu.empty() || walk.empty() || bvh.empty()) return d;
    d.root = mimic::test::temp_dir(tag);
    mimic::test::turned_copies(cmu, d.root / "in" / "cmu", 4);
    mimic::test::turned_copies(walk, d.root / "in" / "walk", 20);
    d.args = quoted(fs::path(cmu).parent_path().string()) + " " + quoted((d.root / "in").string()) + " " + quoted(bvh);
    d.ok = true;
    return d;
}

int batch(const Dataset& d, const std::string& out, const std::string& options, std::string* log = nullptr) {
    std::string ignored;
    return run_command(quoted(cli_path()) + " batch --do hn " + d.args + " -o " + quoted((d.root / out).string()) + " " + options,
                       log ? log : &ignored);
}

TEST(CliBatch, ThirtyTakesSameResultsForJobsAndShardsAndFailuresIsolated) {
    const Dataset d = make_dataset("cli_batch");
    if (!d.ok) GTEST_SKIP() << "test data missing: ../shared/data/mocap or assimp-testmodels";
    std::string log;
    ASSERT_EQ(batch(d, "two", "--jobs 2", &log), 3) << log;
    // Not a terminal: plain progress lines, each failure named, a last line with the totals.
    EXPECT_EQ(log.find('\r'), std::string::npos);
    EXPECT_NE(log.find("mimic batch: failed: " + mimic::test::debian_bvh("01_01.bvh") + ": "), std::string::npos) << log;
    EXPECT_NE(log.find("opensim_blanks_for_missing.trc: "), std::string::npos) << log;
    EXPECT_NE(log.find("mimic batch: 30/30 takes"), std::string::npos) << log;
    EXPECT_NE(log.find("mimic batch: 28 ok, 2 failed in "), std::string::npos) << log;

    const auto rows = split_lines(slurp((d.root / "two" / "summary.csv").string()));
    ASSERT_EQ(rows.size(), 31u);
    EXPECT_EQ(rows[0], "index,input,output,status,frames,seconds,message,marker_set,marker_set_match,performer_height_m,scale");
    std::vector<std::string> failed;
    bool failed_odd = false, failed_even = false;
    for (std::size_t i = 1; i < rows.size(); ++i) {
        EXPECT_EQ(index_of(rows[i]), i - 1) << rows[i];
        if (rows[i].find(",failed,") == std::string::npos) continue;
        failed.push_back(fs::path(rows[i].substr(rows[i].find(',') + 1, rows[i].find(",,failed") - rows[i].find(',') - 1)).filename());
        ((i - 1) % 2 ? failed_odd : failed_even) = true;
    }
    std::sort(failed.begin(), failed.end());
    EXPECT_EQ(failed, (std::vector<std::string>{"01_01.bvh", "opensim_blanks_for_missing.trc"}));
    // Same stems in copy_00..copy_19: output folders named apart by their parent folder.
    const auto files = tree(d.root / "two");
    EXPECT_EQ(files.size(), 28u * 3u + 1u);
    EXPECT_TRUE(files.count("copy_00_cmu_02_05/hn.csv"));
    EXPECT_TRUE(files.count("copy_19_opensim_subject01_walk1/hn.json"));
    EXPECT_TRUE(files.count("mocap_cmu_02_05/hn.csv"));  // the original shares the stem too
    EXPECT_TRUE(files.count("pig_static_trial/hn.csv"));  // a stem of its own stays plain
    EXPECT_EQ(std::count(files.at("copy_03_cmu_02_05/hn.csv").begin(), files.at("copy_03_cmu_02_05/hn.csv").end(), '\n'),
              1855);

    ASSERT_EQ(batch(d, "one", "--jobs 1 --quiet", &log), 3);
    EXPECT_EQ(log, "") << "--quiet prints nothing";
    EXPECT_EQ(tree(d.root / "one"), files);

    // A shard exits 3 only when one of its own takes failed.
    const int odd_status = failed_odd ? 3 : 0, even_status = failed_even ? 3 : 0;
    ASSERT_EQ(batch(d, "shards", "--jobs 2 --shard 1/2", &log), odd_status) << log;
    EXPECT_NE(log.find("(shard 1 of 2, 30 takes in all)"), std::string::npos) << log;
    ASSERT_EQ(batch(d, "shards", "--jobs 1 --shard 0/2"), even_status);
    auto merged = split_lines(slurp((d.root / "shards" / "summary.shard-0-of-2.csv").string()));
    const auto odd = split_lines(slurp((d.root / "shards" / "summary.shard-1-of-2.csv").string()));
    ASSERT_EQ(merged.size(), 16u);
    ASSERT_EQ(odd.size(), 16u);
    merged.insert(merged.end(), odd.begin() + 1, odd.end());
    std::sort(merged.begin() + 1, merged.end(), [](const std::string& a, const std::string& b) { return index_of(a) < index_of(b); });
    EXPECT_EQ(merged, rows);
    auto sharded = tree(d.root / "shards");
    EXPECT_EQ(sharded.erase("summary.shard-0-of-2.csv") + sharded.erase("summary.shard-1-of-2.csv"), 2u);
    auto whole = files;
    whole.erase("summary.csv");
    EXPECT_EQ(sharded, whole);
    fs::remove_all(d.root);
}

// Starts `mimic batch` as a child process with stdout/stderr to /dev/null; returns its pid.
pid_t spawn_batch(const std::vector<std::string>& args) {
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int null = ::open("/dev/null", O_WRONLY);
        ::dup2(null, 1);
        ::dup2(null, 2);
        std::vector<char*> argv;
        for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    return pid;
}

std::size_t finished_folders(const fs::path& out) {
    std::size_t n = 0;
    std::error_code ec;
    // Only folders under their final name: a staging folder already holds its batch.json just
    // before the rename, and counting it let the kill land with only 2 takes complete.
    for (fs::directory_iterator it(out, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.find(".partial-") != std::string::npos || name.find(".old-") != std::string::npos) continue;
        n += fs::exists(it->path() / "batch.json");
    }
    return n;
}

TEST(CliBatch, KilledBatchLeavesOnlyCompleteFoldersAndResumeFinishesIt) {
    MIMIC_REQUIRE_FILE(cmu, mimic::test::data_file("mocap/cmu_02_05.c3d"));
    const fs::path root = mimic::test::temp_dir("cli_batch_kill");
    mimic::test::turned_copies(cmu, root / "in", 24);
    const fs::path clean = root / "clean", killed = root / "killed";
    std::string log;
    ASSERT_EQ(run_command(quoted(cli_path()) + " batch --do hn " + quoted((root / "in").string()) + " -o " + quoted(clean.string()) +
                              " --jobs 2 --quiet", &log), 0) << log;

    const pid_t pid = spawn_batch({cli_path(), "batch", "--do", "hn", (root / "in").string(), "-o", killed.string(), "--jobs", "2"});
    ASSERT_GT(pid, 0);
    // Kill it once a few takes are done (at most 60 s of waiting).
    for (int i = 0; i < 60000 && finished_folders(killed) < 3; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the batch ended before it could be killed";

    // What the kill left: complete folders equal to the clean run's, staging folders, no summary.
    std::size_t complete = 0, partial = 0;
    for (const auto& e : fs::directory_iterator(killed)) {
        const std::string name = e.path().filename().string();
        if (name.find(".partial-") != std::string::npos) {
            ++partial;
            continue;
        }
        ASSERT_TRUE(e.is_directory()) << name;
        ++complete;
        EXPECT_EQ(tree(e.path()), tree(clean / name)) << name;
    }
    EXPECT_GE(complete, 3u);
    EXPECT_LT(complete, 24u);
    EXPECT_FALSE(fs::exists(killed / "summary.csv"));
    std::cerr << "killed after " << complete << " of 24 takes, " << partial << " staging folders left\n";

    ASSERT_EQ(run_command(quoted(cli_path()) + " batch --do hn " + quoted((root / "in").string()) + " -o " + quoted(killed.string()) +
                              " --jobs 2 --resume", &log), 0) << log;
    EXPECT_NE(log.find("24 ok (" + std::to_string(complete) + " kept from an earlier run), 0 failed"), std::string::npos) << log;
    EXPECT_EQ(tree(killed), tree(clean));  // summary.csv included, and no staging folder left
    fs::remove_all(root);
}

TEST(CliBatch, RefusedCommandLinesExitWithStatusTwo) {
    MIMIC_REQUIRE_FILE(cmu, mimic::test::data_file("mocap/cmu_02_05.c3d"));
    const fs::path root = mimic::test::temp_dir("cli_batch_refused");
    const std::string without_job = quoted(cli_path()) + " batch " + quoted(cmu) + " -o " + quoted((root / "out").string());
    const std::string base = without_job + " --do hn";
    const std::vector<std::pair<std::string, std::string>> cases{
        {" --shard 2/2", "mimic: error: --shard 2/2: index 2 must be below the count 2 (shards are 0-based: 0 to 1)\n"},
        {" --shard 1/0", "mimic: error: --shard 1/0: the shard count N must be at least 1\n"},
        {" --shard two", "mimic: error: --shard two: expected I/N with whole numbers, e.g. 0/4 (shards are 0-based)\n"},
        {" --do nothing", "mimic: error: --do nothing: unknown job (known: retarget, hn, clean)\n"},
        {" " + quoted((root / "missing.c3d").string()), "mimic: error: " + (root / "missing.c3d").string() + ": no such file or folder\n"},
    };
    for (const auto& [extra, message] : cases) {
        std::string out;
        const bool names_a_job = extra.find("--do") != std::string::npos;
        EXPECT_EQ(run_command((names_a_job ? without_job : base) + extra, &out), 2) << extra << ": " << out;
        EXPECT_EQ(out, message) << extra;
    }
    std::string out;
    std::ofstream(root / "a_file") << "x";
    EXPECT_EQ(run_command(quoted(cli_path()) + " batch --do hn " + quoted(cmu) + " -o " + quoted((root / "a_file").string()), &out), 2);
    EXPECT_EQ(out, "mimic: error: " + (root / "a_file").string() + ": exists and is not a folder\n");
    EXPECT_EQ(run_command(base + " --robot no_such_robot", &out), 2) << out;
    EXPECT_NE(out.find("no_such_robot"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(root / "out")) << "a refused command writes nothing";
    // With a robot, the takes are scaled to its height: hrp2 is 1.539 m.
    ASSERT_EQ(run_command(base + " --robot hrp2 --quiet", &out), 0) << out;
    const auto rows = split_lines(slurp((root / "out" / "summary.csv").string()));
    ASSERT_EQ(rows.size(), 2u);
    // Performer 1.741 m scaled by 1.539 / 1.741 = 0.8840.
    // The reader's one warning: the CMU lab's own fills (C3D residual 0), kept but not measurements.
    EXPECT_EQ(rows[1], "0," + cmu +
                           ",cmu_02_05,ok,1854,15.442,550 samples of 8 markers filled by the file's writer (residual 0): "
                           "kept but not used as measurements,cmu41,1.0000,1.7410,0.8840");
    fs::remove_all(root);
}

// --do clean: each take's folder holds cleaned.c3d (the fills marked, residual 0) and
// cleaning.json; the summary counts what was filled; other cleaning flags redo a resumed take.
TEST(CliBatch, CleanJobWritesCleanedTakesAndCountsTheFills) {
    MIMIC_REQUIRE_FILE(cmu, mimic::test::data_file("mocap/cmu_02_05.c3d"));
    MIMIC_REQUIRE_FILE(walk, mimic::test::data_file("mocap/opensim_subject01_walk1.trc"));
    const fs::path root = mimic::test::temp_dir("cli_batch_clean");
    const std::string base = quoted(cli_path()) + " batch --do clean " + quoted(cmu) + " " + quoted(walk) + " --quiet -o " +
                             quoted((root / "out").string());
    std::string out;
    ASSERT_EQ(run_command(base, &out), 0) << out;
    auto rows = split_lines(slurp((root / "out" / "summary.csv").string()));
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_NE(rows[0].find(",message,missing_samples,filled_by_segment,filled_by_smoother,still_missing,impossible_samples"),
              std::string::npos)
        << rows[0];
    // RSHN's three missing frames at the start of CMU 02_05 come from its segment; no sample of
    // either take is impossible.
    EXPECT_EQ(rows[1].substr(rows[1].size() - 10), ",3,3,0,0,0") << rows[1];
    EXPECT_EQ(rows[2].substr(rows[2].size() - 10), ",0,0,0,0,0") << rows[2];
    const fs::path cleaned = root / "out" / "cmu_02_05" / "cleaned.c3d";
    ASSERT_TRUE(fs::exists(cleaned));
    ASSERT_EQ(run_command(quoted(cli_path()) + " inspect " + quoted(cleaned.string()), &out), 0) << out;
    EXPECT_NE(out.find("warning    553 samples of 9 markers filled by the file's writer (residual 0)"), std::string::npos) << out;
    const std::string json = slurp((root / "out" / "cmu_02_05" / "cleaning.json").string());
    EXPECT_NE(json.find("\"options\": \"gaps: segments (fast) then RTS up to 1 s; low-pass: zero-phase 6 Hz, order 2 per pass\""),
              std::string::npos) << json;
    // --resume keeps takes made with the same flags and redoes them under others.
    const auto before = fs::last_write_time(cleaned);
    ASSERT_EQ(run_command(base + " --resume", &out), 0) << out;
    EXPECT_EQ(fs::last_write_time(cleaned), before);
    ASSERT_EQ(run_command(base + " --resume --cutoff 12", &out), 0) << out;
    EXPECT_NE(slurp((root / "out" / "cmu_02_05" / "cleaning.json").string()).find("zero-phase 12 Hz"), std::string::npos);
    // Cleaning keeps the lab frame: a robot or a marker set has no meaning here.
    EXPECT_EQ(run_command(base + " --robot hrp2", &out), 2) << out;
    EXPECT_NE(out.find("--do clean writes the cleaned takes in their own frame"), std::string::npos) << out;
    fs::remove_all(root);
}

}  // namespace

namespace {

// The default job retargets: each take's folder is what `mimic retarget` writes, and the summary
// carries its quality figures; the take without arm markers fails alone.
TEST(CliBatch, RetargetJobWritesRetargetFoldersAndQualityColumns) {
    MIMIC_REQUIRE_FILE(still, mimic::test::data_file("mocap/pig_static_trial.c3d"));
    MIMIC_REQUIRE_FILE(blanks, mimic::test::data_file("mocap/opensim_blanks_for_missing.trc"));
    const fs::path root = mimic::test::temp_dir("cli_batch_retarget");
    std::string log;
    EXPECT_EQ(run_command(quoted(cli_path()) + " batch " + quoted(still) + " " + quoted(blanks) + " --robot hrp2 --jobs 2 -o " +
                              quoted((root / "out").string()),
                          &log),
              3)
        << log;
    const auto rows = split_lines(slurp((root / "out" / "summary.csv").string()));
    ASSERT_EQ(rows.size(), 3U) << log;
    EXPECT_NE(rows[0].find("head_rms_m,com_rms_m,left_wrist_rms_m"), std::string::npos) << rows[0];
    EXPECT_NE(rows[0].find("joint_position_violations,joint_velocity_violations,zmp_inside_fraction,self_collision_frames,"
                           "feet_fixed_suitable,feet_fixed_issues"),
              std::string::npos) << rows[0];
    const std::string& ok = rows[1].find("pig_static_trial") != std::string::npos ? rows[1] : rows[2];
    const std::string& failed = &ok == &rows[1] ? rows[2] : rows[1];
    EXPECT_NE(ok.find(",ok,498,"), std::string::npos) << ok;
    EXPECT_NE(ok.find(",0,0,"), std::string::npos) << "zero joint position and velocity violations: " << ok;
    EXPECT_EQ(ok.substr(ok.size() - 16), ",1,,feet-fixed,0") << "the standing trial suits feet-fixed retargeting, auto keeps the feet fixed: " << ok;
    EXPECT_NE(failed.find(",failed,"), std::string::npos) << failed;
    for (const char* file : {"motion.csv", "motion.json", "targets.csv", "metrics.json", "report.md"})
        EXPECT_TRUE(fs::exists(root / "out" / "pig_static_trial" / file)) << file;
    EXPECT_FALSE(fs::exists(root / "out" / "opensim_blanks_for_missing"));
    // The closing line counts the self-collisions of the takes that ran (the standing trial: none).
    EXPECT_NE(log.find("mimic batch: 1 ok, 1 failed; self-collisions on 0 of 1 takes (0 frames) in "), std::string::npos)
        << log;
}

// --mode reaches every take: the walk steps under auto, stands feet fixed when asked, and the
// take's folder holds the stepping files only when it stepped.
TEST(CliBatch, ModeChoosesStepping) {
    MIMIC_REQUIRE_FILE(walk, mimic::test::data_file("mocap/opensim_subject01_walk1.trc"));
    const fs::path root = mimic::test::temp_dir("cli_batch_mode");
    for (const char* mode : {"auto", "feet-fixed"}) {
        const fs::path out = root / mode;
        std::string log;
        ASSERT_EQ(run_command(quoted(cli_path()) + " batch " + quoted(walk) + " --robot hrp2 --jobs 1 --mode " + mode +
                                  " -o " + quoted(out.string()),
                              &log),
                  0)
            << log;
        const auto rows = split_lines(slurp((out / "summary.csv").string()));
        ASSERT_EQ(rows.size(), 2U) << log;
        const bool stepping = std::string(mode) == "auto";
        EXPECT_EQ(rows[1].substr(rows[1].rfind(',', rows[1].size() - 3) + 1), stepping ? "stepping,3" : "feet-fixed,0")
            << rows[1];
        EXPECT_EQ(fs::exists(out / "opensim_subject01_walk1" / "stances.csv"), stepping);
        EXPECT_EQ(fs::exists(out / "opensim_subject01_walk1" / "footprints.csv"), stepping);
    }
    std::string log;
    EXPECT_EQ(run_command(quoted(cli_path()) + " batch " + quoted(walk) + " --robot hrp2 --mode hopping -o " +
                              quoted((root / "bad").string()),
                          &log),
              1)
        << log;
    EXPECT_NE(log.find("--mode"), std::string::npos) << log;
}

}  // namespace
