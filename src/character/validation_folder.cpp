#include "src/character/validation_folder.hpp"

#include <fstream>
#include <set>
#include <string>
#include <system_error>

#include <nlohmann/json.hpp>

namespace mimic::character {

namespace fs = std::filesystem;

const OutputFolderKind& validation_output_kind() {
    static const OutputFolderKind kind{
        "mimic validate-character", "validation.json", kReplaceWhole,
        [](const fs::path& dir) {
            std::ifstream in(dir / "validation.json");
            if (!in) return false;
            const auto j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
            return j.is_object() && j.contains("thesis") && j.contains("runs") && j["runs"].is_array();
        },
        [](const fs::path& dir, const std::string& name) {
            static const std::set<std::string> files{"markers.trc", "validation.json", "validation.md"};
            if (files.count(name)) return true;
            // A run folder (original/, proportioned/) is a retarget output with the character beside
            // it, and nothing else: a user's file inside makes it the user's.
            if ((name != "original" && name != "proportioned") || !has_mimic_motion_json(dir / name)) return false;
            std::error_code ec;
            for (fs::directory_iterator it(dir / name, ec), end; !ec && it != end; it.increment(ec)) {
                const std::string entry = it->path().filename().string();
                if (entry != "character.urdf" && entry != "character.map.json" &&
                    !retarget_output_kind().writes(dir / name, entry))
                    return false;
            }
            return !ec;
        }};
    return kind;
}

}  // namespace mimic::character
