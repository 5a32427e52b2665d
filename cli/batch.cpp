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
#include "formats/output_folder.hpp"
#include "src/batch/batch_engine.hpp"
#include "src/batch/clean_job.hpp"
#include "src/batch/hn_job.hpp"
#include "src/batch/retarget_job.hpp"

namespace mimic::cli {

namespace {

// For a job with a self_collision_frames column (retarget): "; self-collisions on K of N takes (F
// frames)", and how many takes could not be checked; "" for other jobs.
std::string self_collision_totals(const batch::BatchJob& job, const std::vector<batch::TakeRow>& rows) {
    const auto column = std::find(job.columns.begin(), job.columns.end(), "self_collision_frames");
    if (column == job.columns.end()) return "";
    const auto k = static_cast<std::size_t>(column - job.columns.begin());
    std::size_t takes = 0, colliding = 0, unchecked = 0;
    long frames = 0;
    for (const auto& r : rows) {
        if (r.status != "ok" || k >= r.outcome.values.size()) continue;
        ++takes;
        const std::string& v = r.outcome.values[k];
        if (v.empty()) {
            ++unchecked;  // the take's metrics say why (self_collisions.reason)
        } else if (v != "0") {
            ++colliding;
            frames += std::stol(v);
        }
    }
    std::string out = "; self-collisions on " + std::to_string(colliding) + " of " + std::to_string(takes) + " takes (" +
                      std::to_string(frames) + " frames)";
    if (unchecked > 0) out += ", " + std::to_string(unchecked) + " not checked";
    return out;
}

struct BatchArgs {
    std::vector<std::string> inputs;
    std::string output, job = "retarget", robot, map, stack, marker_set, subject, shard, mode = "auto";
    unsigned jobs = 0;
    bool resume = false, quiet = false, overwrite = false;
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
             if (a.robot.empty()) throw std::invalid_argument("--do retarget needs --robot (hrp2 or a URDF file)");
             pipeline::RetargetOptions options;
             options.mode = pipeline::parse_balance_mode(a.mode);
             options.human.marker_set = a.marker_set;
             options.human.subject = a.subject;
             apply_batch_cleaning(a, options.human.cleaning);
             auto setup = std::make_shared<const retarget::RobotSetup>(retarget::load_robot_setup(a.robot, a.map, a.stack));
             std::cout << retarget::describe_map_guess(*setup) << std::flush;
             return batch::make_retarget_job(std::move(setup), options);
         }},
        {"hn", [](const BatchArgs& a) {
             hn::HumanOptions options;
             options.marker_set = a.marker_set;
             options.subject = a.subject;
             apply_batch_cleaning(a, options.cleaning);
             if (!a.robot.empty()) options.calibration.target_height_m = batch::robot_height_for_hn(a.robot);
             return batch::make_hn_job(options);
         }},
        {"clean", [](const BatchArgs& a) {
             if (!a.robot.empty() || !a.marker_set.empty() || !a.subject.empty())
                 throw std::invalid_argument("--do clean writes the cleaned takes in their own frame: no --robot, --markerset or --subject");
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
    const OutputFolderClaim claim = claim_output_folder(a.output, batch::batch_output_kind(), a.overwrite);
    // --resume into its own earlier output replaces nothing it can keep: the final line says what was kept.
    if (!a.quiet && !claim.note.empty() && !(claim.earlier_output && a.resume))
        std::cerr << "mimic batch: " << claim.note << "\n";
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
        std::cerr << self_collision_totals(job, rows);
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
    cmd->add_option("-o,--output", a->output,
                    "output folder: one folder per take and summary.csv; an earlier batch output there is written "
                    "into (--resume keeps its finished takes), any other non-empty folder refused")
        ->required();
    cmd->add_option("--do", a->job, "the job per take: retarget (mimic retarget's outputs), hn (the Humanoid Normalized model) or clean "
                    "(cleaned.c3d and cleaning.json, as mimic clean)")
        ->capture_default_str();
    cmd->add_option("--robot", a->robot, "retarget: built-in hrp2 or a URDF file (Unitree's g1_29dof_rev_1_0.urdf and h1.urdf, not shipped, get "
                    "their built-in maps from the file name); hn: hrp2, g1, h1 (built-in maps) or a map file, to scale to "
                    "its height");
    cmd->add_option("--map", a->map, "retarget: robot map JSON (default: built-in, or guessed from the URDF)");
    cmd->add_option("--mode", a->mode, "retarget: auto (the default: stepping for a take whose performer steps or whose feet "
                    "travel), feet-fixed or stepping, as mimic retarget --mode")
        ->check(CLI::IsMember({"auto", "feet-fixed", "stepping"}));
    cmd->add_option("--stack", a->stack, "retarget: task stack, built-in feet_fixed (the default with the feet fixed), stepping (the default when stepping), head_first, thesis_8_levels or character, or a JSON file");
    cmd->add_option("--markerset", a->marker_set, "marker set for every take: " + kMarkerSetHelp +
                                                      "; default: a markerset.json beside the take, else chosen per take");
    cmd->add_option("--subject", a->subject, kSubjectHelp + "; a markerset.NAME.json beside the take is then used first");
    cmd->add_option("-j,--jobs", a->jobs, "worker threads (default: the machine's hardware threads)")
        ->check(CLI::Range(1u, 4096u));
    cmd->add_option("--shard", a->shard, "I/N: do only takes k with k mod N == I (0-based; for job arrays)");
    cmd->add_flag("--resume", a->resume, "keep the take folders a previous run finished");
    cmd->add_flag("--overwrite", a->overwrite,
                  "write into an output folder that holds entries mimic did not write (a take's folder of the same "
                  "name is replaced, the others kept); without it such a folder is refused");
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
