#include "clean_job.hpp"

#include <filesystem>

#include "formats/atomic_file.hpp"
#include "formats/c3d_writer.hpp"
#include "formats/capture_file.hpp"

namespace mimic::batch {

BatchJob make_clean_job(const capture::CleaningOptions& options) {
    BatchJob job;
    job.name = "clean";
    job.config = capture::describe_cleaning(options);
    // impossible_samples: of missing_samples, those the sample check rejected (sample_check.hpp).
    job.columns = {"missing_samples", "filled_by_segment", "filled_by_smoother", "still_missing", "impossible_samples"};
    job.accepts = [](const std::filesystem::path& f) { return has_marker_extension(f.string()); };
    job.run = [options](const std::string& input, const std::filesystem::path& folder) {
        MarkerTake take = read_marker_file(input);
        const std::string warnings = joined_warnings(take);
        const capture::CleaningReport report = capture::clean_take(take, {}, options);
        const std::string output = (folder / "cleaned.c3d").string();
        write_c3d(take, output);
        const std::string json = capture::cleaning_report_json(take, report, options, input, "cleaned.c3d");
        write_file_atomically((folder / "cleaning.json").string(), [&](std::ostream& out) { out << json; });
        TakeOutcome o;
        o.frames = take.frame_count();
        o.seconds = take.duration_s();
        o.message = warnings;
        const capture::MarkerCleaning& t = report.total;
        o.values = {std::to_string(t.missing_before), std::to_string(t.by_segment), std::to_string(t.by_smoother),
                    std::to_string(t.missing_after), std::to_string(t.rejected)};
        return o;
    };
    return job;
}

}  // namespace mimic::batch
