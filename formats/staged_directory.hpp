// An output folder written as a whole: every file goes into a staging folder beside the target,
// and commit() renames the staging folder onto the target. An interrupted or failed run leaves no
// half-written output folder under the target's name, only a "<name>.partial-*" folder that the
// destructor removes (and that a later run ignores), so `batch --resume` can trust that a folder
// with the final name is complete.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace mimic {

class StagedDirectory {
public:
    // Creates "<final_dir>.partial-<pid>-<n>" (n unique within the process, so threads of one
    // batch never share a staging folder). Throws FormatError naming final_dir when it cannot.
    explicit StagedDirectory(std::filesystem::path final_dir);
    ~StagedDirectory();
    StagedDirectory(const StagedDirectory&) = delete;
    StagedDirectory& operator=(const StagedDirectory&) = delete;

    const std::filesystem::path& staging() const { return staging_; }
    const std::filesystem::path& final_dir() const { return final_; }
    // Path of a file inside the staging folder.
    std::string file(std::string_view name) const;

    // Moves the staging folder onto final_dir, replacing an earlier folder of that name (which is
    // moved aside first and removed after, so the target is never missing a file it had). Throws
    // FormatError naming final_dir on failure; the staging folder is then removed.
    void commit();
    bool committed() const { return committed_; }

private:
    std::filesystem::path final_;
    std::filesystem::path staging_;
    bool committed_ = false;
};

// "<path>.<tag>-<pid>-<n>": a sibling name unique to this process and call (thread-safe).
std::filesystem::path unique_sibling(const std::filesystem::path& path, std::string_view tag);

}  // namespace mimic
