#include "text_cells.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace mimic::text {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Appends the space-separated runs of `s` to `cells`.
void split_on_spaces(std::string_view s, std::vector<std::string_view>& cells) {
    std::size_t i = 0;
    const std::size_t n = s.size();
    while (i < n) {
        while (i < n && is_space(s[i])) ++i;
        if (i == n) break;
        const std::size_t start = i;
        while (i < n && !is_space(s[i])) ++i;
        cells.push_back(s.substr(start, i - start));
    }
}

}  // namespace

bool LineCursor::next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const char* begin = text_.data() + pos_;
    const char* end = text_.data() + text_.size();
    const char* p = begin;
    while (p != end && *p != '\n' && *p != '\r') ++p;
    line = std::string_view(begin, static_cast<std::size_t>(p - begin));
    terminated_ = p != end;
    if (p != end) {
        if (*p == '\r' && p + 1 != end && p[1] == '\n') ++p;
        ++p;
    }
    pos_ = static_cast<std::size_t>(p - text_.data());
    ++line_number_;
    return true;
}

std::string_view trim(std::string_view s) {
    std::size_t b = 0, e = s.size();
    while (b < e && is_space(s[b])) ++b;
    while (e > b && is_space(s[e - 1])) --e;
    return s.substr(b, e - b);
}

bool is_blank(std::string_view s) { return trim(s).empty(); }

bool split_cells(std::string_view line, std::vector<std::string_view>& cells, bool split_spaced_cells) {
    cells.clear();
    if (line.find('\t') == std::string_view::npos) {
        split_on_spaces(line, cells);
        return false;
    }
    std::size_t start = 0;
    while (true) {
        const std::size_t tab = line.find('\t', start);
        const std::string_view cell = trim(line.substr(start, tab == std::string_view::npos ? line.npos : tab - start));
        if (split_spaced_cells && cell.find(' ') != std::string_view::npos)
            split_on_spaces(cell, cells);
        else
            cells.push_back(cell);
        if (tab == std::string_view::npos) break;
        start = tab + 1;
    }
    return true;
}

NumberKind parse_number(std::string_view cell, double& value) {
    if (cell.empty()) return NumberKind::missing;
    const char* b = cell.data();
    const char* e = b + cell.size();
    if (*b == '+') {
        ++b;
        if (b == e || *b == '+' || *b == '-') return NumberKind::invalid;
    }
    const auto [p, ec] = std::from_chars(b, e, value);
    if (ec != std::errc() || p != e) return NumberKind::invalid;
    if (std::isnan(value)) return NumberKind::missing;
    if (std::isinf(value)) return NumberKind::invalid;
    return NumberKind::value;
}

bool parse_count(std::string_view cell, unsigned long long& value) {
    if (cell.empty()) return false;
    const char* b = cell.data();
    const char* e = b + cell.size();
    if (*b == '+') ++b;
    const auto [p, ec] = std::from_chars(b, e, value);
    return ec == std::errc() && p == e && b != e;
}

std::string quoted(std::string_view s) {
    constexpr std::size_t max_chars = 40;
    std::string out = "'";
    for (std::size_t i = 0; i < s.size() && i < max_chars; ++i) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        out += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
    }
    if (s.size() > max_chars) out += "...";
    return out + "'";
}

bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        char x = a[i], y = b[i];
        if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
        if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
        if (x != y) return false;
    }
    return true;
}

}  // namespace mimic::text
