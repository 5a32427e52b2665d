// Line and cell splitting for the tabular text formats (TRC; the marker CSV in tests): views into
// the text, no allocation per line once the cell buffer has grown, and locale-independent numbers
// (std::from_chars, so a German locale cannot turn "1.5" into 1).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace mimic::text {

// Walks the lines of a text. A line ends at "\n", "\r\n" or a lone "\r" (old Mac exports); the
// terminator is not part of the line. Line numbers count from 1, as editors show them.
class LineCursor {
public:
    explicit LineCursor(std::string_view text) : text_(text) {}

    // The next line, or false at the end of the text.
    bool next(std::string_view& line);
    std::size_t line_number() const { return line_number_; }
    // Whether the line last returned was followed by a line terminator (false: the text ended
    // inside it, as in a file cut short while being written).
    bool last_line_terminated() const { return terminated_; }
    std::size_t position() const { return pos_; }

private:
    std::string_view text_;
    std::size_t pos_ = 0;
    std::size_t line_number_ = 0;
    bool terminated_ = false;
};

// Spaces, tabs, \r, \v and \f at both ends removed.
std::string_view trim(std::string_view s);
bool is_blank(std::string_view s);

// Cells of one line. A line holding a tab is tab-separated: every tab starts a new cell, so
// empty cells (missing values) survive, and each cell is trimmed of spaces. When
// `split_spaced_cells` is set, a tab cell that still holds spaces ("1.5 2.5", mixed separators) is
// split further. A line without tabs is space-separated: cells are runs of non-blank characters.
// Returns true when the line was tab-separated.
bool split_cells(std::string_view line, std::vector<std::string_view>& cells, bool split_spaced_cells);

enum class NumberKind { value, missing, invalid };

// A whole trimmed cell as a number. Empty or NaN in any case ("NaN", "nan", "-nan") is missing;
// "+1.5" is accepted; infinities, trailing garbage and out-of-range values are invalid.
NumberKind parse_number(std::string_view cell, double& value);

// A whole trimmed cell as a non-negative integer (frame numbers, counts).
bool parse_count(std::string_view cell, unsigned long long& value);

// A cell quoted for an error message: at most 40 characters, control bytes shown as '?', so a
// binary file still gives a one-line message.
std::string quoted(std::string_view s);

// ASCII case-insensitive equality (keys, units, "NaN").
bool iequals(std::string_view a, std::string_view b);

}  // namespace mimic::text
