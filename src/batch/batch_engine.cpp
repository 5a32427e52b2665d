#include "batch_engine.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <fstream>
#include <set>
#include <string>
#include <system_error>
#include <thread>

#include "formats/format_error.hpp"
#include "formats/staged_directory.hpp"

namespace mimic::batch {

namespace fs = std::filesystem;

namespace {

// The name a leftover entry "<name>.<tag>-<pid>-<n>" belongs to (tags of StagedDirectory, its
// commit and write_file_atomically), or empty when the entry is not one.
std::string leftover_owner(const std::string& entry) {
    for (const char* tag : {".partial-", ".old-", ".tmp-"}) {
        const auto at = entry.rfind(tag);
        if (at == std::string::npos || at == 0) continue;
        const auto rest = at + std::char_traits<char>::length(tag);
        if (rest < entry.size() && entry.find_first_not_of("0123456789-", rest) == std::string::npos)
            return entry.substr(0, at);
    }
    return {};
}

// "summary.csv" or "summary.shard-I-of-N.csv" (summary_file_name).
bool is_summary_name(const std::string& name) {
    if (name == "summary.csv") return true;
    const std::string prefix = "summary.shard-", suffix = ".csv";
    if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 || !name.ends_with(suffix))
        return false;
    const std::string middle = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    const auto of = middle.find("-of-");
    const auto digits = [](const std::string& t) { return !t.empty() && t.find_first_not_of("0123456789") == std::string::npos; };
    return of != std::string::npos && digits(middle.substr(0, of)) && digits(middle.substr(of + 4));
}

bool has_take_record(const fs::path& folder) {
    std::error_code ec;
    return fs::is_regular_file(folder / kTakeRecordFile, ec);
}

TakeRow run_one(const Take& take, const BatchJob& job, const BatchOptions& options) {
    TakeRow row;
    row.index = take.index;
    row.input = take.input;
    row.status = "failed";
    const auto start = std::chrono::steady_clock::now();
    try {
        StagedDirectory staged(options.out_dir / take.name);
        row.outcome = job.run(take.input, staged.staging());
        write_take_record(staged.staging(), job, row.outcome);
        staged.commit();
        row.status = "ok";
        row.output = take.name;
    } catch (const std::bad_alloc&) {
        row.outcome = TakeOutcome{};
        row.outcome.message = "out of memory";
    } catch (const std::exception& e) {
        row.outcome = TakeOutcome{};
        row.outcome.message = e.what();
    } catch (...) {
        row.outcome = TakeOutcome{};
        row.outcome.message = "failed with an unknown exception";
    }
    // Every reason names its take, also when it comes from a bug rather than a reader.
    if (row.status != "ok" && row.outcome.message.rfind(take.input + ":", 0) != 0)
        row.outcome.message = take.input + ": " + row.outcome.message;
    row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return row;
}

}  // namespace

std::vector<Take> shard_takes(const std::vector<Take>& all, const Shard& shard) {
    std::vector<Take> mine;
    for (const auto& t : all)
        if (shard.owns(t.index)) mine.push_back(t);
    return mine;
}

void remove_leftovers(const fs::path& out_dir, const std::set<std::string>& names) {
    std::error_code ec;
    for (fs::directory_iterator it(out_dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string owner = leftover_owner(it->path().filename().string());
        if (!owner.empty() && names.count(owner)) {
            std::error_code ignored;
            fs::remove_all(it->path(), ignored);
        }
    }
}

const OutputFolderKind& batch_output_kind() {
    static const OutputFolderKind kind{
        "mimic batch", "summary.csv, or a take folder with its batch.json",
        "write into it: a take's folder of the same name and the summary are replaced, the other entries kept",
        [](const fs::path& dir) {
            std::error_code ec;
            for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
                const std::string name = it->path().filename().string();
                if (is_summary_name(name)) {
                    std::ifstream in(it->path());
                    std::string header;
                    if (std::getline(in, header) && header.rfind("index,input,output,status,", 0) == 0) return true;
                }
                if (it->is_directory(ec) && has_take_record(it->path())) return true;
                // Another shard's staging folder before its first take is done: shards start together.
                if (!leftover_owner(name).empty()) return true;
            }
            return false;
        },
        [](const fs::path& dir, const std::string& name) {
            return is_summary_name(name) || !leftover_owner(name).empty() || has_take_record(dir / name);
        }};
    return kind;
}

void make_output_folder(const fs::path& out_dir) {
    std::error_code ec;
    if (fs::exists(out_dir, ec) && !fs::is_directory(out_dir, ec))
        throw FormatError(out_dir.string(), "exists and is not a folder");
    fs::create_directories(out_dir, ec);
    if (ec || !fs::is_directory(out_dir))
        throw FormatError(out_dir.string(), "cannot create the output folder" + (ec ? ": " + ec.message() : ""));
}

std::vector<TakeRow> run_batch(const std::vector<Take>& takes, const BatchJob& job, const BatchOptions& options,
                               BatchProgress* progress) {
    make_output_folder(options.out_dir);
    std::set<std::string> names;
    for (const auto& t : takes) names.insert(t.name);
    remove_leftovers(options.out_dir, names);  // one listing of the folder, not one per take

    std::vector<TakeRow> rows(takes.size());
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
        for (std::size_t i; (i = next.fetch_add(1)) < takes.size();) {
            const Take& take = takes[i];
            if (options.resume) {
                const fs::path done = options.out_dir / take.name;
                if (auto kept = read_take_record(done, job)) {
                    rows[i] = TakeRow{take.index, take.input, take.name, "ok", std::move(*kept), true, 0.0};
                    if (progress) progress->take_kept();
                    continue;
                }
            }
            rows[i] = run_one(take, job, options);
            if (progress) {
                if (rows[i].status == "ok") progress->take_done(rows[i].outcome.frames);
                else progress->take_failed(rows[i].outcome.message);
            }
        }
    };
    const unsigned n = std::max(1u, std::min<unsigned>(options.jobs, unsigned(std::max<std::size_t>(1, takes.size()))));
    std::vector<std::thread> threads;
    for (unsigned t = 1; t < n; ++t) {
        try {
            threads.emplace_back(worker);
        } catch (const std::system_error&) {
            break;  // the system refuses more threads: go on with those we have
        }
    }
    worker();
    for (auto& t : threads) t.join();
    return rows;
}

}  // namespace mimic::batch
