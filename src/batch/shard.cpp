#include "shard.hpp"

#include <charconv>
#include <stdexcept>

namespace mimic::batch {

namespace {

bool parse_count(std::string_view s, std::size_t& out) {
    if (s.empty()) return false;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && end == s.data() + s.size();
}

}  // namespace

Shard parse_shard(std::string_view text) {
    const std::string what = "--shard " + std::string(text) + ": ";
    const auto slash = text.find('/');
    Shard s;
    if (slash == std::string_view::npos || !parse_count(text.substr(0, slash), s.index) ||
        !parse_count(text.substr(slash + 1), s.count))
        throw std::invalid_argument(what + "expected I/N with whole numbers, e.g. 0/4 (shards are 0-based)");
    if (s.count == 0) throw std::invalid_argument(what + "the shard count N must be at least 1");
    if (s.index >= s.count)
        throw std::invalid_argument(what + "index " + std::to_string(s.index) + " must be below the count " +
                                    std::to_string(s.count) + " (shards are 0-based: 0 to " +
                                    std::to_string(s.count - 1) + ")");
    return s;
}

std::string summary_file_name(const Shard& shard) {
    if (shard.whole()) return "summary.csv";
    return "summary.shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".csv";
}

}  // namespace mimic::batch
