// mimic batch INPUT... -o DIR [--do retarget|hn|clean] [--robot R] [--jobs N] [--shard I/N] [--resume] [--quiet]:
// one job over many takes (docs/batch.md). Exit status 0 when every take succeeded, 3 when some
// failed (each is a "failed" row of the summary with its reason), 2 when the command itself is
// wrong (an input missing, a bad --shard, an unknown robot).
#include <algorithm>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "cli/cleaning_args.hpp"
#include "cli/commands.hpp"
#include "src/batch/batch_engine.hpp"
#include "src/batch/clean_job.hpp"
#include "src/batch/hn_job.hpp"
#include "src/batch/retarget_job.hpp"

namespace mimic::cli {

namespace {

struct BatchArgs {
    std::vector<std::string> inputs;
    std::string output, job = "retarget", robot, map, stack, marker_set, shard;
    unsigned jobs = 0;
    bool resume = false, quiet = false;
    CleaningArgs cleaning;
};

// The cleaning flags for a job: the batch's workers already run one take per core, so each take's
// segment fill keeps to its worker's thread (CleaningOptions::threads; the output is the same).
void apply_batch_cleaning(const BatchArgs& a, capture::CleaningOptions& options) {
    apply_cleaning_args(a.cleaning, options);
    options.threads = 1;
}

// The jobs `--do` can name. A new job is one more entry: its name, and how to build it from the
// arguments (loading what all takes share, e.g. a robot, once, before the workers start).
struct JobEntry {
    const char* name;
    std::function<batch::BatchJob(const BatchArgs&)> make;
};

const std::vector<JobEntry>& job_entries() {
    static const std::vector<JobEntry> entries{
        {"retarget", [](const BatchArgs& a) {
             if (a.robot.empty()) throw std::invalid_argument("--do retarget needs --robot (hrp2, g1, h1 or a URDF)");
             retarget::RetargetOptions options;
             options.human.marker_set = a.marker_set;
             apply_batch_cleaning(a, options.human.cleaning);
             auto setup = std::make_shared<const retarget::RobotSetup>(retarget::load_robot_setup(a.robot, a.map, a.stack));
             return batch::make_retarget_job(std::move(setup), options);
         }},
        {"hn", [](const BatchArgs& a) {
             HumanOptions options;
             options.marker_set = a.marker_set;
             apply_batch_cleaning(a, options.cleaning);
             if (!a.robot.empty()) options.calibration.target_height_m = batch::robot_height_for_hn(a.robot);
             return batch::make_hn_job(options);
         }},
        {"clean", [](const BatchArgs& a) {
             if (!a.robot.empty() || !a.marker_set.empty())
                 throw std::invalid_argument("--do clean writes the cleaned takes in their own frame: no --robot or --markerset");
             capture::CleaningOptions options;
             apply_batch_cleaning(a, options);
             return batch::make_clean_job(options);
         }},
    };
    return entries;
}

batch::BatchJob make_job(const BatchArgs& a) {
    std::string known;
    for (const auto& e : job_entries()) {
        if (a.job == e.name) return e.make(a);
        known += (known.empty() ? "" : ", ") + std::string(e.name);
    }
    throw std::invalid_argument("--do " + a.job + ": unknown job (known: " + known + ")");
}

int run(const BatchArgs& a) {
    const batch::Shard shard = a.shard.empty() ? batch::Shard{} : batch::parse_shard(a.shard);
    const batch::BatchJob job = make_job(a);
    const auto all = batch::collect_takes(a.inputs, job.accepts, a.output);
    if (all.empty()) throw std::invalid_argument("no takes found in the inputs for the " + job.name + " job");
    const auto takes = batch::shard_takes(all, shard);

    batch::BatchOptions options;
    options.out_dir = a.output;
    options.jobs = a.jobs ? a.jobs : std::max(1u, std::thread::hardware_concurrency());
    options.resume = a.resume;
    options.shard = shard;
    batch::make_output_folder(options.out_dir);  // refused before any progress is drawn
    const auto mode = a.quiet                ? batch::BatchProgress::Mode::quiet
                      : ::isatty(STDERR_FILENO) ? batch::BatchProgress::Mode::terminal
                                                : batch::BatchProgress::Mode::log;
    batch::BatchProgress progress(std::cerr, mode, takes.size());
    const auto rows = batch::run_batch(takes, job, options, &progress);
    progress.finish();

    const std::string summary = (options.out_dir / batch::summary_file_name(shard)).string();
    batch::remove_leftovers(options.out_dir, {batch::summary_file_name(shard)});
    batch::write_summary_csv(summary, job, rows);

    std::size_t failed = 0, kept = 0;
    for (const auto& r : rows) {
        failed += r.status != "ok";
        kept += r.resumed;
    }
    if (!a.quiet) {
        const auto s = progress.state();
        std::cerr << "mimic batch: " << rows.size() - failed << " ok";
        if (kept) std::cerr << " (" << kept << " kept from an earlier run)";
        std::cerr << ", " << failed << " failed";
        if (!shard.whole()) std::cerr << " (shard " << shard.index << " of " << shard.count << ", " << all.size() << " takes in all)";
        char buf[64];
        std::snprintf(buf, sizeof buf, " in %.1f s", s.elapsed_s);
        std::cerr << buf << "; summary: " << summary << "\n";
    }
    return failed ? 3 : 0;
}

}  // namespace

void add_batch_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("batch", "Run a job over many takes: threads, cluster shards, resume, summary CSV");
    auto a = std::make_shared<BatchArgs>();
    cmd->add_option("INPUT", a->inputs, "take files, or folders searched recursively")->required();
    cmd->add_option("-o,--output", a->output, "output folder: one folder per take and summary.csv")->required();
    cmd->add_option("--do", a->job, "the job per take: retarget (mimic retarget's outputs), hn (the Humanoid Normalized model) or clean "
                    "(cleaned.c3d and cleaning.json, as mimic clean)")
        ->capture_default_str();
    cmd->add_option("--robot", a->robot, "robot: built-in name (hrp2, g1, h1) or a URDF (retarget); hn: a name or map file, to scale to its height");
    cmd->add_option("--map", a->map, "retarget: robot map JSON (default: built-in, or guessed from the URDF)");
    cmd->add_option("--stack", a->stack, "retarget: task stack, built-in name or JSON file (default: feet_fixed)");
    cmd->add_option("--markerset", a->marker_set, "marker-set profile for every take (default: chosen per take)");
    cmd->add_option("-j,--jobs", a->jobs, "worker threads (default: the machine's hardware threads)")
        ->check(CLI::Range(1u, 4096u));
    cmd->add_option("--shard", a->shard, "I/N: do only takes k with k mod N == I (0-based; for job arrays)");
    cmd->add_flag("--resume", a->resume, "keep the take folders a previous run finished");
    cmd->add_flag("-q,--quiet", a->quiet, "no progress or summary on stderr");
    add_cleaning_options(*cmd, a->cleaning);
    cmd->footer("Exit status: 0 all takes ok, 3 some failed (see summary.csv), 2 the command was refused.\n"
                "Example: mimic batch captures/ -o out --robot hrp2 --jobs 2 --shard $SLURM_ARRAY_TASK_ID/8 --resume");
    cmd->callback([a] {
        const int status = run(*a);
        if (status != 0) throw ExitStatus{status};
    });
}

}  // namespace mimic::cli
