#include "trc_header.hpp"

#include <set>

#include "format_error.hpp"

namespace mimic::trc {

namespace {

// Limits that no real capture reaches (100 million frames is 28 hours at 1 kHz) but that keep a
// corrupt header from being taken at its word.
constexpr unsigned long long max_frames = 100'000'000ULL;
constexpr double max_rate_hz = 1e6;

class HeaderReader {
public:
    HeaderReader(text::LineCursor& lines, const std::string& name) : lines_(lines), name_(name) {}

    Header read(std::optional<std::string_view>& first_data_line) {
        read_path_file_type();
        read_keys_and_values();
        read_names();
        read_coordinate_labels(first_data_line);
        return std::move(header_);
    }

private:
    [[noreturn]] void fail(std::size_t line, const std::string& problem) const {
        throw FormatError(name_, "line " + std::to_string(line) + ": " + problem);
    }

    std::string_view next_line(const char* expected) {
        std::string_view line;
        if (!lines_.next(line))
            fail(lines_.line_number() + 1, std::string("file ends inside the header (expected ") + expected + ")");
        return line;
    }

    // Line 1: "PathFileType 4 (X/Y/Z) name"; the name may hold spaces, so it is the remainder.
    void read_path_file_type() {
        std::string_view line;
        if (!lines_.next(line)) throw FormatError(name_, "empty file (not a TRC file)");
        if (line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);  // UTF-8 byte-order mark
        std::string_view rest = line;
        const std::string_view magic = take_token(rest);
        if (!text::iequals(magic, "PathFileType"))
            fail(1, "not a TRC file (expected 'PathFileType', found " + text::quoted(magic) + ")");
        const std::string_view version = take_token(rest);
        header_.metadata["PathFileType"] = std::string(version);
        if (version != "4")
            header_.warnings.push_back("line 1: PathFileType " + text::quoted(version) +
                                       " (only 4 is documented); read as 4");
        std::string_view after = text::trim(rest);
        if (!after.empty() && after.front() == '(') {
            header_.metadata["PathFileType.axes"] = std::string(take_token(rest));
            after = text::trim(rest);
        }
        header_.metadata["PathFileType.name"] = std::string(after);
    }

    static std::string_view take_token(std::string_view& rest) {
        rest = text::trim(rest);
        std::size_t end = 0;
        while (end < rest.size() && rest[end] != ' ' && rest[end] != '\t') ++end;
        const std::string_view token = rest.substr(0, end);
        rest.remove_prefix(end);
        return token;
    }

    // Lines 2 and 3: keys and values, paired by position, looked up by key name.
    void read_keys_and_values() {
        const std::string_view key_line = next_line("the header keys DataRate, CameraRate, NumFrames, ...");
        const std::string_view value_line = next_line("the header values");
        std::vector<std::string_view> keys, values;
        const bool keys_tabbed = text::split_cells(key_line, keys, false);
        const bool values_tabbed = text::split_cells(value_line, values, false);
        if (keys_tabbed != values_tabbed) {  // mixed separators: only the non-empty cells pair up
            std::erase(keys, std::string_view());
            std::erase(values, std::string_view());
        }
        for (std::size_t i = 0; i < keys.size(); ++i)
            if (!keys[i].empty())
                header_.metadata[std::string(keys[i])] = i < values.size() ? std::string(values[i]) : std::string();

        read_rate();
        read_units();
        if (auto frames = value_of("NumFrames")) {
            unsigned long long n = 0;
            if (!text::parse_count(*frames, n)) fail(3, "NumFrames " + text::quoted(*frames) + " is not a frame count");
            if (n > max_frames)
                fail(3, "NumFrames " + std::to_string(n) + " is absurd (more than " + std::to_string(max_frames) + ")");
            header_.num_frames = n;
        }
        if (auto markers = value_of("NumMarkers")) {
            unsigned long long n = 0;
            if (!text::parse_count(*markers, n))
                fail(3, "NumMarkers " + text::quoted(*markers) + " is not a marker count");
            declared_markers_ = n;
        }
    }

    std::optional<std::string> value_of(const char* key) const {
        for (const auto& [k, v] : header_.metadata)
            if (text::iequals(k, key)) return v;
        return std::nullopt;
    }

    void read_rate() {
        const char* key = "DataRate";
        auto rate = value_of(key);
        if (!rate || rate->empty()) {
            key = "CameraRate";
            rate = value_of(key);
            if (!rate || rate->empty()) fail(3, "no DataRate (nor CameraRate) value: the sampling rate is unknown");
            header_.warnings.push_back("line 3: no DataRate; using CameraRate " + *rate + " Hz");
        }
        double hz = 0.0;
        if (text::parse_number(*rate, hz) != text::NumberKind::value || !(hz > 0.0) || hz > max_rate_hz)
            fail(3, std::string(key) + " " + text::quoted(*rate) + " is not a sampling rate in Hz");
        header_.rate_hz = hz;
    }

    void read_units() {
        const auto units = value_of("Units");
        if (!units || units->empty()) fail(3, "no Units value (expected mm, cm or m)");
        const auto factor = metres_per_unit(*units);
        if (!factor) fail(3, "unknown Units " + text::quoted(*units) + " (expected mm, cm or m)");
        header_.units = *units;
        header_.to_metres = *factor;
    }

    // Line 4: "Frame# Time" then the names; in tab files each name is followed by two empty cells.
    void read_names() {
        const std::string_view line = next_line("the 'Frame# Time' marker name line");
        std::vector<std::string_view> cells;
        text::split_cells(line, cells, false);
        const std::string_view first = cells.empty() ? std::string_view() : cells.front();
        if (first.size() < 5 || !text::iequals(first.substr(0, 5), "Frame"))
            fail(4, "expected 'Frame#', 'Time' and the marker names, found " + text::quoted(text::trim(line)));
        std::set<std::string_view> seen;
        for (std::size_t i = 2; i < cells.size(); ++i) {
            if (cells[i].empty()) continue;
            if (!seen.insert(cells[i]).second)
                header_.warnings.push_back("line 4: marker name " + text::quoted(cells[i]) +
                                           " appears twice; lookups by name find the first");
            header_.names.emplace_back(cells[i]);
        }
        if (header_.names.empty()) fail(4, "no marker names after 'Frame# Time'");
        if (declared_markers_ && *declared_markers_ != header_.names.size())
            fail(4, "header NumMarkers is " + std::to_string(*declared_markers_) + " but this line names " +
                        std::to_string(header_.names.size()) + " markers");
        if (!declared_markers_)
            header_.warnings.push_back("line 3: no NumMarkers; using the " + std::to_string(header_.names.size()) +
                                       " names of line 4");
    }

    // Line 5: "X1 Y1 Z1 ..." labels, or (when an exporter left them out) blank or the first row.
    void read_coordinate_labels(std::optional<std::string_view>& first_data_line) {
        std::string_view line;
        if (!lines_.next(line)) return;  // no data: the row reader reports it
        std::vector<std::string_view> cells;
        text::split_cells(line, cells, true);
        std::erase(cells, std::string_view());
        if (cells.empty()) return;
        const std::string_view first = cells.front();
        const bool labels = first.size() >= 2 && (first[0] == 'X' || first[0] == 'x') && first[1] >= '0' &&
                            first[1] <= '9';
        if (!labels) {
            first_data_line = line;
            return;
        }
        if (cells.size() != 3 * header_.names.size())
            header_.warnings.push_back("line 5: " + std::to_string(cells.size()) + " coordinate labels for " +
                                       std::to_string(header_.names.size()) + " markers");
    }

    text::LineCursor& lines_;
    const std::string& name_;
    Header header_;
    std::optional<unsigned long long> declared_markers_;
};

}  // namespace

std::optional<double> metres_per_unit(std::string_view units) {
    for (const char* mm : {"mm", "millimeter", "millimeters", "millimetre", "millimetres"})
        if (text::iequals(units, mm)) return 1e-3;
    for (const char* cm : {"cm", "centimeter", "centimeters", "centimetre", "centimetres"})
        if (text::iequals(units, cm)) return 1e-2;
    for (const char* m : {"m", "meter", "meters", "metre", "metres"})
        if (text::iequals(units, m)) return 1.0;
    return std::nullopt;
}

Header read_header(text::LineCursor& lines, const std::string& name, std::optional<std::string_view>& first_data_line) {
    return HeaderReader(lines, name).read(first_data_line);
}

}  // namespace mimic::trc
