#include "formats/output_folder.hpp"

#include <algorithm>
#include <fstream>
#include <set>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "formats/format_error.hpp"

namespace mimic {

namespace fs = std::filesystem;

namespace {

// "a, b, c and 4 more": enough names to find them, few enough for one line.
std::string some_names(const std::vector<std::string>& names) {
    constexpr std::size_t shown = 3;
    std::string out;
    for (std::size_t i = 0; i < names.size() && i < shown; ++i) out += (i ? ", " : "") + names[i];
    if (names.size() > shown) out += " and " + std::to_string(names.size() - shown) + " more";
    return out;
}

}  // namespace

OutputFolderClaim claim_output_folder(const fs::path& dir, const OutputFolderKind& kind, bool overwrite) {
    std::error_code ec;
    const fs::file_status status = fs::symlink_status(dir, ec);
    if (ec || !fs::exists(status)) return {};
    // Even --overwrite does not turn a user's file into a folder.
    if (!fs::is_directory(fs::status(dir, ec)))
        throw FormatError(dir.string(), "exists and is not a folder");
    std::vector<std::string> all, foreign;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        all.push_back(name);
        if (!kind.writes(dir, name)) foreign.push_back(name + (it->is_directory() ? "/" : ""));
    }
    if (ec) throw FormatError(dir.string(), "cannot list the folder: " + ec.message());
    if (all.empty()) return {};
    std::sort(foreign.begin(), foreign.end());
    const bool own = kind.recognises(dir);
    if (own && foreign.empty()) return {true, "replacing the earlier " + kind.command + " output in " + dir.string()};
    std::sort(all.begin(), all.end());
    const std::string held = foreign.empty() ? some_names(all) : some_names(foreign) + " (not written by " + kind.command + ")";
    if (!overwrite) {
        const std::string what = own ? "an earlier " + kind.command + " output that also holds " + held
                                     : "not an earlier " + kind.command + " output (no " + kind.marker + ") and holds " + held;
        throw FormatError(dir.string(), what + ": refused so as not to delete them; choose another folder, or give "
                                               "--overwrite to " + kind.overwrite_effect);
    }
    return {false, "--overwrite: " + kind.overwrite_effect + " (" + dir.string() + " held " + held + ")"};
}

bool has_mimic_motion_json(const fs::path& dir) {
    std::ifstream in(dir / "motion.json");
    if (!in) return false;
    const auto j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    return j.is_object() && j.contains("provenance") && j["provenance"].is_object() &&
           j["provenance"].contains("mimic_version");
}

const char* const kReplaceWhole = "replace the folder and everything in it";

const OutputFolderKind& retarget_output_kind() {
    static const OutputFolderKind kind{
        "mimic retarget", "motion.json with mimic's provenance", kReplaceWhole, has_mimic_motion_json,
        [](const fs::path&, const std::string& name) {
            static const std::set<std::string> files{"motion.csv", "motion.json", "targets.csv",
                                                     "tracking.csv", "metrics.json", "report.md"};
            return files.count(name) > 0;
        }};
    return kind;
}

}  // namespace mimic
