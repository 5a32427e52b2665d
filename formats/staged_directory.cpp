#include "staged_directory.hpp"

#include <atomic>
#include <system_error>

#include <unistd.h>

#include "format_error.hpp"

namespace mimic {

namespace fs = std::filesystem;

fs::path unique_sibling(const fs::path& path, std::string_view tag) {
    static std::atomic<unsigned long> counter{0};
    fs::path clean = path;
    if (!clean.has_filename()) clean = clean.parent_path();  // "out/" -> "out"
    std::string name = clean.filename().string();
    name += '.';
    name += tag;
    name += '-' + std::to_string(::getpid()) + '-' + std::to_string(counter.fetch_add(1));
    return clean.parent_path() / name;
}

StagedDirectory::StagedDirectory(fs::path final_dir) : final_(std::move(final_dir)) {
    if (!final_.has_filename()) final_ = final_.parent_path();
    std::error_code ec;
    const fs::path parent = final_.parent_path();
    if (!parent.empty()) fs::create_directories(parent, ec);
    if (ec) throw FormatError(final_.string(), "cannot create the parent folder: " + ec.message());
    staging_ = unique_sibling(final_, "partial");
    if (!fs::create_directory(staging_, ec) || ec)
        throw FormatError(final_.string(), "cannot create a staging folder: " +
                                               (ec ? ec.message() : std::string("it exists")));
}

StagedDirectory::~StagedDirectory() {
    if (committed_) return;
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
}

std::string StagedDirectory::file(std::string_view name) const { return (staging_ / name).string(); }

void StagedDirectory::commit() {
    if (committed_) return;
    std::error_code ec;
    fs::path aside;
    if (fs::exists(final_, ec)) {
        if (!fs::is_directory(final_, ec))
            throw FormatError(final_.string(), "exists and is not a folder");
        aside = unique_sibling(final_, "old");
        fs::rename(final_, aside, ec);
        if (ec) throw FormatError(final_.string(), "cannot move the earlier output aside: " + ec.message());
    }
    fs::rename(staging_, final_, ec);
    if (ec) {
        std::error_code ignored;
        if (!aside.empty()) fs::rename(aside, final_, ignored);  // put the earlier output back
        throw FormatError(final_.string(), "cannot move the finished output in place: " + ec.message());
    }
    committed_ = true;
    if (!aside.empty()) fs::remove_all(aside, ec);
}

}  // namespace mimic
