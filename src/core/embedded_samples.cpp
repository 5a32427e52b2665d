#include "embedded_samples.hpp"

namespace mimic {

bool embedded_sample(std::string_view relative_path, std::string_view& text) {
    for (std::size_t i = 0; i < detail::kEmbeddedFileCount; ++i) {
        if (relative_path == detail::kEmbeddedFiles[i].path) {
            text = detail::kEmbeddedFiles[i].text;
            return true;
        }
    }
    return false;
}

std::vector<std::string> embedded_samples_in(std::string_view folder) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < detail::kEmbeddedFileCount; ++i) {
        std::string_view p = detail::kEmbeddedFiles[i].path;
        if (p.substr(0, folder.size()) == folder) out.emplace_back(p);
    }
    return out;
}

}  // namespace mimic
