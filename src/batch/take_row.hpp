// TakeRow: the result of one take in a batch, as a line of the summary CSV and as the record
// "batch.json" the engine leaves in each finished output folder (so that --resume can write the
// same summary row for a take it skips as the run that made it).
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "src/batch/batch_job.hpp"
#include "src/batch/take_list.hpp"

namespace mimic::batch {

inline constexpr const char* kTakeRecordFile = "batch.json";

struct TakeRow {
    std::size_t index = 0;
    std::string input;
    std::string output;   // folder name under the batch folder; empty when the take failed
    std::string status;   // "ok" or "failed"
    TakeOutcome outcome;  // message: the one-line reason when failed
    bool resumed = false; // kept from an earlier run (--resume); not in the CSV
    double wall_s = 0.0;  // processing time; on stderr only, so rows stay reproducible
};

// The summary columns: index, input, output, status, frames, seconds, message, then the job's.
std::vector<std::string> summary_columns(const BatchJob& job);
// One CSV line (RFC 4180 quoting; newlines in a message become spaces), without the newline.
std::string summary_line(const TakeRow& row, std::size_t job_columns);
// Writes the whole summary atomically: header, then the rows in the order given.
void write_summary_csv(const std::string& path, const BatchJob& job, const std::vector<TakeRow>& rows);

// The record of a finished take, written into its staging folder before commit.
void write_take_record(const std::filesystem::path& folder, const BatchJob& job, const TakeOutcome& outcome);
// The outcome recorded in a finished folder, or nothing when the folder has no readable record
// for this job and config (made by another tool, another job or other options: the take is then
// redone).
std::optional<TakeOutcome> read_take_record(const std::filesystem::path& folder, const BatchJob& job);

}  // namespace mimic::batch
