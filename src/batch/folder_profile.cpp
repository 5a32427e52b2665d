#include "folder_profile.hpp"

#include <filesystem>

namespace mimic::batch {

hn::HumanOptions options_for_take(const hn::HumanOptions& options, const std::string& input) {
    if (!options.marker_set.empty() || options.profile) return options;
    const std::filesystem::path folder = std::filesystem::path(input).parent_path();
    hn::HumanOptions out = options;
    std::error_code ec;
    if (!options.subject.empty()) {
        const auto per_subject = folder / ("markerset." + options.subject + ".json");
        if (std::filesystem::is_regular_file(per_subject, ec)) {
            out.marker_set = per_subject.string();
            return out;
        }
    }
    if (const auto beside = folder / kFolderProfile; std::filesystem::is_regular_file(beside, ec))
        out.marker_set = beside.string();
    return out;
}

}  // namespace mimic::batch
