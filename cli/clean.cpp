// mimic clean TAKE -o cleaned.c3d|.trc|.csv [cleaning flags] [--json R]:
// the cleaning stage alone (src/capture/take_cleaning.hpp), in the lab's own frame and units, so a
// lab can look at the filled take in its own tools before anything is retargeted. A C3D output
// keeps the filled samples marked (residual 0, formats/c3d_writer.hpp), with the take's analog
// channels, events and computed points; TRC and CSV have no place for the marks. No marker set is
// needed: the segment fill finds each lost marker's mates in the data (rigid_segment_fill.hpp).
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "cli/cleaning_args.hpp"
#include "cli/commands.hpp"
#include "formats/atomic_file.hpp"
#include "formats/c3d_writer.hpp"
#include "formats/capture_file.hpp"
#include "formats/format_error.hpp"
#include "formats/marker_writers.hpp"

namespace mimic::cli {

namespace {

// One row per marker that had missing samples; the name column as wide as the longest name
// listed (at least 9, the CMU and Plug-in Gait names fit).
void print_table(std::ostream& out, const MarkerTake& take, const capture::CleaningReport& r) {
    std::size_t width = 9;
    bool any = false;
    for (std::size_t m = 0; m < r.markers.size(); ++m)
        if (r.markers[m].missing_before > 0) width = std::max(width, take.names()[m].size()), any = true;
    if (!any) {
        out << "no sample is missing\n";
        return;
    }
    out << std::left << std::setw(int(width)) << "marker" << std::right
        << "  missing  impossible  by segment  by smoother  still missing\n";
    for (std::size_t m = 0; m < r.markers.size(); ++m) {
        const capture::MarkerCleaning& c = r.markers[m];
        if (c.missing_before == 0) continue;
        out << std::left << std::setw(int(width)) << take.names()[m] << std::right << ' ' << std::setw(8) << c.missing_before
            << ' ' << std::setw(11) << c.rejected << ' ' << std::setw(11) << c.by_segment << ' ' << std::setw(12) << c.by_smoother << ' ' << std::setw(14)
            << c.missing_after << '\n';
    }
}

}  // namespace

void add_clean_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("clean", "Fill the gaps of a marker take and low-pass it; write the cleaned take");
    struct Args {
        std::string file, output, json;
        CleaningArgs cleaning;
    };
    auto a = std::make_shared<Args>();
    cmd->add_option("TAKE", a->file, "marker take: C3D or TRC")->required();
    cmd->add_option("-o,--output", a->output,
                    "output file: .c3d (filled samples marked by residual 0, analog and events kept), .trc or .csv")
        ->required();
    cmd->add_option("--json", a->json, "also write what was filled, marker by marker, to this JSON file");
    add_cleaning_options(*cmd, a->cleaning);
    cmd->footer("Positions stay in the take's own frame and units (no floor frame, no scaling).\n"
                "Example: mimic clean take.c3d --cutoff 12 -o take.clean.c3d");
    cmd->callback([a] {
        const std::string ext = lower_extension(a->output);
        if (ext != ".c3d" && ext != ".trc" && ext != ".csv")
            throw FormatError(a->output, "output must end in .c3d, .trc or .csv");
        MarkerTake take = read_marker_file(a->file);
        capture::CleaningOptions options;
        apply_cleaning_args(a->cleaning, options);
        const capture::CleaningReport report = capture::clean_take(take, {}, options);
        const std::vector<std::string>& notes = report.notes;
        if (ext == ".c3d") write_c3d(take, a->output);
        else if (ext == ".trc") write_trc(take, a->output);
        else write_marker_csv(take, a->output);
        if (!a->json.empty()) {
            const std::string j = capture::cleaning_report_json(take, report, options, a->file, a->output);
            write_file_atomically(a->json, [&](std::ostream& out) { out << j; });
        }
        for (const auto& w : take.provenance.warnings) std::cerr << "mimic clean: " << a->file << ": " << w << "\n";
        for (const auto& n : notes) std::cerr << "mimic clean: " << n << "\n";
        print_table(std::cerr, take, report);
        std::cerr << "mimic clean: " << take.frame_count() << (take.frame_count() == 1 ? " frame" : " frames") << " of "
                  << take.marker_count() << (take.marker_count() == 1 ? " marker" : " markers") << " written to " << a->output;
        if (ext == ".c3d") std::cerr << " (filled samples marked: residual 0)";
        else if (report.total.by_segment + report.total.by_smoother > 0)
            std::cerr << " (" << ext.substr(1) << " cannot mark the filled samples; write .c3d to keep the marks)";
        std::cerr << "\n";
    });
}

}  // namespace mimic::cli
