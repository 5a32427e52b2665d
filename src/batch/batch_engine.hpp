// The batch engine: runs a job on the takes of one shard with N worker threads, each take into
// its own output folder written whole (StagedDirectory), each failure isolated to its row.
//
// Guarantees: a folder <out>/<name> exists only complete; the rows come back in take order and,
// like the files, do not depend on the thread count or the shard split; --resume keeps the
// folders a previous run finished and removes what a killed run left (<name>.partial-*,
// <name>.old-*).
#pragma once

#include <cstddef>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "formats/output_folder.hpp"
#include "src/batch/batch_job.hpp"
#include "src/batch/batch_progress.hpp"
#include "src/batch/shard.hpp"
#include "src/batch/take_list.hpp"
#include "src/batch/take_row.hpp"

namespace mimic::batch {

struct BatchOptions {
    std::filesystem::path out_dir;
    unsigned jobs = 1;    // worker threads (>= 1)
    bool resume = false;  // keep finished folders that carry this job's record
    Shard shard;
};

// The takes of `all` that `shard` owns, in order.
std::vector<Take> shard_takes(const std::vector<Take>& all, const Shard& shard);

// Runs `job` on every take (already the shard's). `progress` may be null. Never throws for a
// take's failure; throws FormatError only when the output folder itself cannot be created.
std::vector<TakeRow> run_batch(const std::vector<Take>& takes, const BatchJob& job, const BatchOptions& options,
                               BatchProgress* progress = nullptr);

// What a batch writes into its output folder, for the output-folder rule (formats/output_folder.hpp):
// summary.csv or summary.shard-I-of-N.csv, one folder per take holding its record (batch.json),
// and the leftovers of a killed run. Recognised by a summary whose header is the batch's or by a
// take folder with its record or a staging folder, so a killed run's folder (no summary yet) is
// resumed too, and shards started together into one folder do not refuse each other.
// --overwrite writes into a folder that holds other entries: only a take's folder of the same
// name and the summary are replaced, the rest is left as it is.
const OutputFolderKind& batch_output_kind();

// Creates the batch's output folder (and its parents); FormatError naming it when it cannot.
void make_output_folder(const std::filesystem::path& out_dir);

// Removes "<name>.partial-*", "<name>.old-*" and "<name>.tmp-*" for the names given: leftovers
// of a run killed before it could clean up. Only the owner of a take (its shard) removes them, so
// a live process of another shard never loses its staging folder. run_batch calls it first.
void remove_leftovers(const std::filesystem::path& out_dir, const std::set<std::string>& names);

}  // namespace mimic::batch
