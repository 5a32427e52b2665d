// TRC data rows: "frame time x1 y1 z1 x2 ...", after the header of trc_header.cpp.
//
// Decisions on rows that do not hold exactly 2 + 3 * markers cells (documented in
// trc_reader.hpp): trailing empty cells beyond that count are trailing separators and ignored;
// other extra cells are an error. A short row is accepted when its absent tail can only be empty
// cells (it ends on a marker boundary, or its last cell is already empty: exporters strip
// trailing tabs); its absent markers are missing. Any other short row is an error, except the
// file's last line cut off before its line end, which is dropped with a warning (a file whose
// writer was interrupted). A marker with only some coordinates present is missing as a whole.
#include "trc_reader.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <system_error>

#include "format_error.hpp"
#include "text_cells.hpp"
#include "text_file.hpp"
#include "trc_header.hpp"

namespace mimic {

namespace {

class RowReader {
public:
    RowReader(const trc::Header& header, const std::string& name, MarkerTake& take)
        : header_(header), name_(name), take_(take), expected_cells_(2 + 3 * header.names.size()) {}

    // Parses one non-blank data line into frame `frame`. Returns false when the line is the
    // unterminated last line of the file and too short: the caller drops it.
    bool read(std::string_view line, std::size_t line_number, std::size_t frame, bool last_unterminated) {
        text::split_cells(line, cells_, true);
        std::size_t n = cells_.size();
        while (n > expected_cells_ && cells_[n - 1].empty()) --n;
        if (n > expected_cells_) fail_count(line_number, n);
        if (n < expected_cells_) {
            const bool tail_is_empty = n >= 2 && ((n - 2) % 3 == 0 || cells_[n - 1].empty());
            if (!tail_is_empty) {
                if (last_unterminated) {
                    take_.provenance.warnings.push_back(
                        "line " + std::to_string(line_number) + ": last row cut short (" + std::to_string(n) +
                        " of " + std::to_string(expected_cells_) + " values); dropped");
                    return false;
                }
                fail_count(line_number, n);
            }
            ++short_rows_;
        }
        read_frame_number(line_number, frame);
        read_time(line_number);
        read_positions(line_number, frame, n);
        return true;
    }

    std::size_t short_rows() const { return short_rows_; }
    std::size_t partial_samples() const { return partial_samples_; }
    std::size_t renumbered_line() const { return renumbered_line_; }

private:
    [[noreturn]] void fail(std::size_t line, const std::string& problem) const {
        throw FormatError(name_, "line " + std::to_string(line) + ": " + problem);
    }
    [[noreturn]] void fail_count(std::size_t line, std::size_t found) const {
        fail(line, "expected " + std::to_string(expected_cells_) + " values, found " + std::to_string(found));
    }

    void read_frame_number(std::size_t line, std::size_t frame) {
        unsigned long long number = 0;
        if (!text::parse_count(cells_[0], number) || number > std::numeric_limits<std::size_t>::max() / 2)
            fail(line, "frame number " + text::quoted(cells_[0]) + " is not a whole number");
        if (frame == 0) take_.first_frame = static_cast<std::size_t>(number);
        else if (number != take_.first_frame + frame && renumbered_line_ == 0) renumbered_line_ = line;
    }

    // The time column is checked but not used: it is rounded (often to 1 ms), the rate is not.
    void read_time(std::size_t line) const {
        double t = 0.0;
        if (text::parse_number(cells_[1], t) == text::NumberKind::invalid)
            fail(line, "time " + text::quoted(cells_[1]) + " is not a number");
    }

    // A sample whose cells are all empty or NaN is missing (OpenSim writes NaN for a missing
    // marker). One holding a non-finite number, an infinity, or NaN beside numbers, is a damaged
    // sample: missing too, and listed in MarkerTake::non_finite so that cleaning and `mimic
    // inspect` name it (src/capture/sample_check.hpp).
    void read_positions(std::size_t line, std::size_t frame, std::size_t cell_count) {
        const std::size_t markers = header_.names.size();
        double* row = take_.positions().data() + frame * markers * 3;
        for (std::size_t m = 0; m < markers; ++m) {
            double xyz[3];
            int present = 0, nan_cells = 0, infinite = 0;
            for (std::size_t a = 0; a < 3; ++a) {
                const std::size_t c = 2 + 3 * m + a;
                if (c >= cell_count) break;
                auto kind = text::parse_number(cells_[c], xyz[a]);
                if (kind == text::NumberKind::invalid && is_infinite(cells_[c])) {
                    ++infinite;
                    continue;
                }
                if (kind == text::NumberKind::invalid)
                    fail(line, "value " + text::quoted(cells_[c]) + " of marker " + text::quoted(header_.names[m]) +
                                   " is not a number");
                present += kind == text::NumberKind::value;
                nan_cells += kind == text::NumberKind::missing && !cells_[c].empty();
            }
            if (infinite > 0 || (nan_cells > 0 && present > 0)) {
                take_.non_finite.push_back({frame, m});  // the row is NaN-initialised: missing
            } else if (present == 3) {
                for (std::size_t a = 0; a < 3; ++a) row[3 * m + a] = xyz[a] * header_.to_metres;
            } else if (present > 0) {
                ++partial_samples_;  // the row is NaN-initialised: the marker stays missing
            }
        }
    }

    // "inf", "-Infinity", or a number too large for a double ("1e999").
    static bool is_infinite(std::string_view cell) {
        const std::string s(cell);
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        return !s.empty() && end == s.c_str() + s.size() && std::isinf(v);
    }

    const trc::Header& header_;
    const std::string& name_;
    MarkerTake& take_;
    const std::size_t expected_cells_;
    std::vector<std::string_view> cells_;
    std::size_t short_rows_ = 0;
    std::size_t partial_samples_ = 0;
    std::size_t renumbered_line_ = 0;
};

// Data rows in the rest of the text (non-blank lines), counted before allocating so that memory
// follows the size of the text, never a header count.
std::size_t count_rows(std::string_view rest, bool first_line_is_data) {
    std::size_t rows = first_line_is_data ? 1 : 0;
    text::LineCursor lines(rest);
    std::string_view line;
    while (lines.next(line)) rows += !text::is_blank(line);
    return rows;
}

void check_size(std::size_t rows, std::size_t markers, std::size_t text_bytes, const std::string& name) {
    // A full-width row spends at least one byte (a separator) per value; only rows stripped of
    // trailing empty cells spend less. Four values per byte of text leaves room for those and
    // bounds the allocation (32 bytes of doubles per byte of input) for a hostile file.
    const std::size_t limit = 4 * text_bytes + 3 * markers;
    if (rows > limit / (3 * markers))
        throw FormatError(name, std::to_string(rows) + " rows of " + std::to_string(markers) +
                                    " markers cannot come from " + std::to_string(text_bytes) +
                                    " bytes (most rows are far shorter than the header says)");
}

void add_summary_warnings(const trc::Header& header, const RowReader& rows, MarkerTake& take) {
    if (header.num_frames && *header.num_frames != take.frame_count())
        take.provenance.warnings.push_back("header NumFrames is " + std::to_string(*header.num_frames) +
                                           " but the file holds " + std::to_string(take.frame_count()) +
                                           " rows; read " + std::to_string(take.frame_count()));
    if (rows.short_rows())
        take.provenance.warnings.push_back(std::to_string(rows.short_rows()) +
                                           " rows end early; their absent markers are missing");
    if (rows.partial_samples())
        take.provenance.warnings.push_back(std::to_string(rows.partial_samples()) +
                                           " samples had only some of x, y, z; read as missing");
    if (!take.non_finite.empty())
        take.provenance.warnings.push_back(std::to_string(take.non_finite.size()) +
                                           " samples with a non-finite coordinate (infinity, or NaN beside numbers); read as missing");
    if (rows.renumbered_line())
        take.provenance.warnings.push_back("line " + std::to_string(rows.renumbered_line()) +
                                           ": frame numbers are not consecutive; frames are read in file order");
}

}  // namespace

MarkerTake parse_trc(std::string_view text, const std::string& name) {
    text::LineCursor lines(text);
    std::optional<std::string_view> first_data_line;
    trc::Header header = trc::read_header(lines, name, first_data_line);

    const std::size_t rows = count_rows(text.substr(lines.position()), first_data_line.has_value());
    if (rows == 0) throw FormatError(name, "no data rows after the header");
    check_size(rows, header.names.size(), text.size(), name);

    MarkerTake take(header.names, header.rate_hz, rows);
    take.provenance.file = name;
    take.provenance.format = "trc";
    take.provenance.source_units = header.units;
    take.provenance.to_metres = header.to_metres;
    take.provenance.metadata = header.metadata;
    take.provenance.warnings = header.warnings;

    RowReader reader(header, name, take);
    std::size_t frame = 0;
    if (first_data_line) {
        // Line 5 held data; the cursor is just past it, so its line number is current.
        if (reader.read(*first_data_line, lines.line_number(), frame, !lines.last_line_terminated())) ++frame;
    }
    std::string_view line;
    while (lines.next(line)) {
        if (text::is_blank(line)) continue;
        if (reader.read(line, lines.line_number(), frame, !lines.last_line_terminated())) ++frame;
    }
    if (frame == 0) throw FormatError(name, "no complete data row after the header");
    take.truncate_frames(frame);
    add_summary_warnings(header, reader, take);
    return take;
}

MarkerTake read_trc(const std::string& path) {
    return parse_trc(read_text_file(path, "TRC file"), path);
}

}  // namespace mimic
