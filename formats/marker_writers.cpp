// TRC layout of OpenSim's own files (as the shared opensim_*.trc): tab-separated, the eight standard
// header keys, names each followed by two empty cells, "X1 Y1 Z1" labels, a blank line, then
// rows "frame time x y z ...", missing samples as empty cells. Numbers go through std::to_chars:
// '.' decimal whatever the locale.
#include "marker_writers.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <ostream>

#include "atomic_file.hpp"
#include "format_error.hpp"
#include "trc_header.hpp"

namespace mimic {

namespace {

// Shortest text that reads back to the same double.
void append_exact(std::string& out, double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

void append_fixed(std::string& out, double v, int digits) {
    char buf[512];  // room for the 309 integer digits of DBL_MAX plus the decimals
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, digits);
    if (r.ec == std::errc()) out.append(buf, r.ptr);
    else append_exact(out, v);
}

void check_take(const MarkerTake& take, const std::string& path, bool needs_markers) {
    if (!(take.rate_hz() > 0.0) || !std::isfinite(take.rate_hz()))
        throw FormatError(path, "cannot write a take without a valid rate (" + std::to_string(take.rate_hz()) + " Hz)");
    if (needs_markers && take.marker_count() == 0) throw FormatError(path, "cannot write a TRC file without markers");
    for (const auto& n : take.names())
        if (n.empty() || n.find_first_of("\t\r\n") != std::string::npos)
            throw FormatError(path, "marker name '" + n + "' is empty or holds a tab or line break");
}

void write_trc_rows(std::ostream& out, const MarkerTake& take, double per_metre, int digits, const std::string& path) {
    std::string line;
    for (std::size_t f = 0; f < take.frame_count(); ++f) {
        line.clear();
        line += std::to_string(take.first_frame + f);
        line += '\t';
        append_exact(line, double(f) / take.rate_hz());
        for (std::size_t m = 0; m < take.marker_count(); ++m) {
            const bool visible = take.visible(f, m);
            const auto p = take.at(f, m);
            for (int a = 0; a < 3; ++a) {
                line += '\t';
                if (!visible) continue;
                const double v = p[a] * per_metre;
                if (!std::isfinite(v))  // 1e306 m in mm: "inf" would make the file unreadable
                    throw FormatError(path, "marker '" + take.names()[m] + "' value too large for the units");
                append_fixed(line, v, digits);
            }
        }
        line += '\n';
        out << line;
    }
}

std::string csv_cell(const std::string& s) {
    if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

}  // namespace

void write_trc(const MarkerTake& take, const std::string& path, const TrcWriteOptions& options) {
    const auto metres = trc::metres_per_unit(options.units);
    if (!metres) throw FormatError(path, "unknown TRC units '" + options.units + "' (expected mm, cm or m)");
    if (options.precision < 0 || options.precision > 17)
        throw FormatError(path, "TRC precision " + std::to_string(options.precision) + " is outside 0..17");
    check_take(take, path, true);

    write_file_atomically(path, [&](std::ostream& out) {
        std::string rate;
        append_exact(rate, take.rate_hz());
        const std::string frames = std::to_string(take.frame_count());
        out << "PathFileType\t4\t(X/Y/Z)\t" << std::filesystem::path(path).filename().string() << '\n'
            << "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
            << rate << '\t' << rate << '\t' << frames << '\t' << std::to_string(take.marker_count()) << '\t'
            << options.units << '\t' << rate << '\t' << std::to_string(take.first_frame) << '\t' << frames << '\n';
        out << "Frame#\tTime";
        for (const auto& n : take.names()) out << '\t' << n << "\t\t";
        out << "\n\t";
        for (std::size_t m = 1; m <= take.marker_count(); ++m) {
            const std::string i = std::to_string(m);  // not operator<<: a global locale could group digits
            out << "\tX" << i << "\tY" << i << "\tZ" << i;
        }
        out << "\n\n";
        write_trc_rows(out, take, 1.0 / *metres, options.precision, path);
    });
}

void write_marker_csv(const MarkerTake& take, const std::string& path) {
    check_take(take, path, false);
    write_file_atomically(path, [&](std::ostream& out) {
        out << "time";
        for (const auto& n : take.names())
            out << ',' << csv_cell(n + "_x") << ',' << csv_cell(n + "_y") << ',' << csv_cell(n + "_z");
        out << '\n';
        std::string line;
        for (std::size_t f = 0; f < take.frame_count(); ++f) {
            line.clear();
            append_exact(line, double(f) / take.rate_hz());
            for (std::size_t m = 0; m < take.marker_count(); ++m) {
                const bool visible = take.visible(f, m);
                const auto p = take.at(f, m);
                for (int a = 0; a < 3; ++a) {
                    line += ',';
                    if (visible) append_exact(line, p[a]);
                }
            }
            line += '\n';
            out << line;
        }
    });
}

}  // namespace mimic
