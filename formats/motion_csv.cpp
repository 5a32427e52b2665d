#include "formats/motion_csv.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "formats/atomic_file.hpp"
#include "formats/format_error.hpp"
#include "formats/text_cells.hpp"
#include "formats/text_file.hpp"

namespace mimic {

using text::is_blank;
using text::NumberKind;
using text::parse_number;
using text::quoted;
using text::trim;

namespace {

constexpr const char* kBaseColumns[] = {"time", "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"};

}  // namespace

void write_motion_csv(const RobotMotion& m, const std::string& path) {
    const Eigen::Index nq = 7 + Eigen::Index(m.joint_names.size());
    if (m.q.rows() != nq || m.q.cols() != Eigen::Index(m.times.size()))
        throw FormatError(path, "motion has " + std::to_string(m.q.rows()) + " rows for " +
                                    std::to_string(m.joint_names.size()) + " joints");
    if (!m.q.allFinite()) throw FormatError(path, "motion holds a non-finite value: not written");
    write_file_atomically(path, [&](std::ostream& out) {
        out.imbue(std::locale::classic());
        out.precision(9);
        for (std::size_t c = 0; c < 8; ++c) out << (c ? "," : "") << kBaseColumns[c];
        for (const auto& name : m.joint_names) out << ',' << name;
        out << '\n';
        for (Eigen::Index f = 0; f < m.q.cols(); ++f) {
            out << m.times[std::size_t(f)];
            for (Eigen::Index r = 0; r < nq; ++r) out << ',' << m.q(r, f);
            out << '\n';
        }
    });
}

RobotMotion read_motion_csv(const std::string& path) {
    return parse_motion_csv(read_text_file(path, "motion CSV"), path);
}

RobotMotion parse_motion_csv(std::string_view text, const std::string& path) {
    std::size_t position = 0;
    // The next line without its '\n' (a '\r' before it is trimmed with the cells); false at the end.
    auto next_line = [&](std::string_view& line) {
        if (position >= text.size()) return false;
        const std::size_t end = text.find('\n', position);
        line = text.substr(position, end == std::string_view::npos ? std::string_view::npos : end - position);
        position = end == std::string_view::npos ? text.size() : end + 1;
        return true;
    };
    std::string_view line;
    if (!next_line(line)) throw FormatError(path, "empty file: expected a header line");
    RobotMotion m;
    std::vector<std::string> header;
    for (std::size_t start = 0;;) {
        const std::size_t comma = line.find(',', start);
        header.emplace_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
    }
    if (header.size() < 8) throw FormatError(path, "line 1: expected the columns time,base_x,...,base_qz first");
    for (std::size_t c = 0; c < 8; ++c)
        if (header[c] != kBaseColumns[c])
            throw FormatError(path, "line 1: column " + std::to_string(c + 1) + " is " + quoted(header[c]) +
                                        ", expected " + kBaseColumns[c]);
    m.joint_names.assign(header.begin() + 8, header.end());
    const std::size_t columns = header.size();
    std::vector<double> values;
    std::size_t line_number = 1;
    while (next_line(line)) {
        ++line_number;
        if (is_blank(line)) continue;
        std::size_t count = 0, start = 0;
        while (start <= line.size()) {
            const std::size_t comma = line.find(',', start);
            const std::string_view cell = trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
            double v = 0;
            if (parse_number(cell, v) != NumberKind::value)
                throw FormatError(path, "line " + std::to_string(line_number) + ": " + quoted(cell) + " is not a number");
            if (count == columns)
                throw FormatError(path, "line " + std::to_string(line_number) + ": more than " + std::to_string(columns) + " values");
            values.push_back(v);
            ++count;
            if (comma == std::string_view::npos) break;
            start = comma + 1;
        }
        if (count != columns)
            throw FormatError(path, "line " + std::to_string(line_number) + ": " + std::to_string(count) +
                                        " values, expected " + std::to_string(columns));
        m.times.push_back(values[values.size() - columns]);
    }
    m.q.resize(Eigen::Index(columns - 1), Eigen::Index(m.times.size()));
    for (std::size_t f = 0; f < m.times.size(); ++f)
        for (std::size_t c = 1; c < columns; ++c) m.q(Eigen::Index(c - 1), Eigen::Index(f)) = values[f * columns + c];
    if (m.times.size() >= 2 && m.times[1] > m.times[0]) m.rate_hz = 1.0 / (m.times[1] - m.times[0]);
    return m;
}

}  // namespace mimic
