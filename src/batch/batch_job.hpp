// BatchJob: what `mimic batch` does to one take. The engine (batch_engine.hpp) knows nothing of the
// work itself; a job says which files it reads, which numbers it adds to the summary, and how to
// turn one input into the files of one output folder. A second job (retarget) is one more
// BatchJob; the engine, the sharding, --resume and the summary stay as they are.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "formats/marker_take.hpp"

namespace mimic::batch {

// What a job reports about one finished take (one summary row).
struct TakeOutcome {
    std::size_t frames = 0;           // frames processed (progress: frames/s)
    double seconds = 0.0;             // duration of the take (s), not processing time: rows must
                                      // not depend on the machine, --jobs or --shard
    std::string message;              // one line; warnings worth reading (empty when none)
    std::vector<std::string> values;  // one per BatchJob::columns, already formatted
};

struct BatchJob {
    std::string name;                  // "hn", "retarget"
    // The options that change the outputs ("height 1.539, marker set chosen per take"), kept in
    // each take's record: --resume redoes a take made with other options.
    std::string config;
    std::vector<std::string> columns;  // job-specific summary columns, after the common ones
    // Files of a folder input that the job takes (by name; e.g. ".c3d" and ".trc").
    std::function<bool(const std::filesystem::path& file)> accepts;
    // Reads `input` and writes the take's files into `folder`, an empty private folder that
    // appears under its final name only after this returns (StagedDirectory). Called from
    // several threads at once: it must not touch shared mutable state. Throws on failure
    // (FormatError or anything else); the engine turns that into a "failed" row.
    std::function<TakeOutcome(const std::string& input, const std::filesystem::path& folder)> run;
};

// The reader's warnings about a take on one line ("; " between them), for TakeOutcome::message.
inline std::string joined_warnings(const MarkerTake& take) {
    std::string out;
    for (const auto& w : take.provenance.warnings) out += (out.empty() ? "" : "; ") + w;
    return out;
}

}  // namespace mimic::batch
