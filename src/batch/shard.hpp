// --shard I/N: which takes of a batch this process does, so that N processes (a Slurm job array,
// a Kubernetes indexed job) share one dataset without talking to each other. Take k of the sorted
// input list belongs to shard k mod N; I is 0-based like SLURM_ARRAY_TASK_ID (with --array=0-N-1)
// and JOB_COMPLETION_INDEX.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace mimic::batch {

struct Shard {
    std::size_t index = 0;
    std::size_t count = 1;

    bool whole() const { return count == 1; }
    bool owns(std::size_t take) const { return take % count == index; }
};

// Parses "I/N" (decimal, 0 <= I < N). Throws std::invalid_argument with a one-line message
// saying what is wrong ("--shard 2/2: index 2 must be below the count 2 (shards are 0-based)").
Shard parse_shard(std::string_view text);

// "summary.csv" for the whole batch, "summary.shard-I-of-N.csv" for a shard.
std::string summary_file_name(const Shard& shard);

}  // namespace mimic::batch
