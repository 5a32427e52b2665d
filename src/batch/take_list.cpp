#include "take_list.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>
#include <system_error>

namespace mimic::batch {

namespace fs = std::filesystem;

namespace {

fs::path absolute_normal(const fs::path& p) {
    std::error_code ec;
    fs::path a = fs::weakly_canonical(p, ec);
    if (ec) a = fs::absolute(p, ec).lexically_normal();
    return a;
}

bool inside(const fs::path& p, const fs::path& dir) {
    if (dir.empty()) return false;
    auto d = dir.begin();
    for (auto it = p.begin(); d != dir.end(); ++it, ++d)
        if (it == p.end() || *it != *d) return false;
    return true;
}

// Parent folder names of `file`, nearest first.
std::vector<std::string> parents(const fs::path& file) {
    std::vector<std::string> out;
    for (fs::path p = file.parent_path(); p.has_filename(); p = p.parent_path()) out.push_back(p.filename().string());
    return out;
}

std::string with_parents(const fs::path& file, std::size_t depth) {
    const auto ps = parents(file);
    std::string name = file.stem().string();
    for (std::size_t d = 0; d < depth && d < ps.size(); ++d) name = ps[d] + "_" + name;
    return name;
}

bool reserved(const std::string& name) {
    return name.empty() || name == "." || name == ".." || name.rfind("summary.", 0) == 0;
}

}  // namespace

std::vector<std::string> output_names(const std::vector<fs::path>& files) {
    std::vector<std::string> names(files.size());
    std::map<std::string, std::vector<std::size_t>> by_stem;
    for (std::size_t i = 0; i < files.size(); ++i) by_stem[files[i].stem().string()].push_back(i);
    for (const auto& [stem, group] : by_stem) {
        if (group.size() == 1) {
            names[group[0]] = stem;
            continue;
        }
        std::size_t deepest = 0;
        for (std::size_t i : group) deepest = std::max(deepest, parents(files[i]).size());
        // The fewest parent folders that tell the group apart as well as folders can (none when
        // they all share the folder: the extension does it below).
        std::size_t depth = 0, best = 1;
        for (std::size_t d = 1; d <= deepest && best < group.size(); ++d) {
            std::set<std::string> seen;
            for (std::size_t i : group) seen.insert(with_parents(files[i], d));
            if (seen.size() > best) {
                best = seen.size();
                depth = d;
            }
        }
        std::map<std::string, std::size_t> count;
        for (std::size_t i : group) ++count[with_parents(files[i], depth)];
        for (std::size_t i : group) {
            names[i] = with_parents(files[i], depth);
            if (count[names[i]] > 1) {  // same folder, same stem: tell apart by extension
                std::string ext = files[i].extension().string();
                if (!ext.empty()) names[i] += "_" + ext.substr(1);
            }
        }
    }
    // Last resort, in list order: numbered suffixes.
    std::set<std::string> taken;
    for (auto& n : names) {
        if (!reserved(n) && taken.insert(n).second) continue;
        for (int k = 2;; ++k) {
            const std::string candidate = (n.empty() ? std::string("take") : n) + "-" + std::to_string(k);
            if (taken.insert(candidate).second) {
                n = candidate;
                break;
            }
        }
    }
    return names;
}

std::vector<Take> collect_takes(const std::vector<std::string>& inputs,
                                const std::function<bool(const fs::path&)>& accepts, const fs::path& exclude) {
    const fs::path excluded = exclude.empty() ? fs::path() : absolute_normal(exclude);
    std::map<fs::path, std::string> found;  // absolute path -> path as given or found (first wins)
    for (const auto& in : inputs) {
        std::error_code ec;
        const auto status = fs::status(in, ec);
        if (ec || !fs::exists(status)) throw std::invalid_argument(in + ": no such file or folder");
        if (!fs::is_directory(status)) {
            found.emplace(absolute_normal(in), in);
            continue;
        }
        fs::recursive_directory_iterator it(in, fs::directory_options::skip_permission_denied, ec), end;
        if (ec) throw std::invalid_argument(in + ": cannot read the folder: " + ec.message());
        for (; it != end; it.increment(ec)) {
            if (ec) throw std::invalid_argument(in + ": cannot read the folder: " + ec.message());
            const fs::path abs = absolute_normal(it->path());
            if (it->is_directory(ec)) {
                if (inside(abs, excluded)) it.disable_recursion_pending();
                continue;
            }
            if (it->is_regular_file(ec) && accepts(it->path())) found.emplace(abs, it->path().string());
        }
    }
    std::vector<fs::path> files;
    for (const auto& [abs, given] : found) files.push_back(abs);
    const auto names = output_names(files);
    std::vector<Take> takes;
    std::size_t i = 0;
    for (const auto& [abs, given] : found) {
        takes.push_back({i, given, names[i]});
        ++i;
    }
    return takes;
}

}  // namespace mimic::batch
