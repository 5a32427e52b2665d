// mimic markerset guess TAKE [-o PROFILE.json] [--subject NAME]: a marker-set profile guessed from
// a take's labels (src/hn/markerset_guess.hpp). Prints which labels it placed, each landmark's
// markers, the labels it could not place, the standing-frame checks and the HN elements the
// profile cannot build; writes the profile for the user to read, edit and pass with --markerset.
// Exit 0 when the profile builds every HN element and the checks pass, 2 otherwise (the profile is
// written all the same, with '?' placeholders where markers were not found).
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "cli/commands.hpp"
#include "formats/atomic_file.hpp"
#include "formats/capture_file.hpp"
#include "formats/format_error.hpp"
#include "src/hn/markerset_guess.hpp"
#include "src/hn/take_subjects.hpp"

namespace mimic::cli {

namespace {

std::string alternatives_text(const hn::LandmarkDef& l) {
    std::string out;
    for (const auto& alt : l.alternatives) {
        std::string one;
        for (const auto& m : alt) one += (one.empty() ? "" : " ") + m;
        out += (out.empty() ? "" : "  |  ") + one;
    }
    return out;
}

void print_guess(const hn::MarkerSetGuess& g, std::size_t labels, std::ostream& out) {
    out << "placed     " << g.placed.size() << " of " << labels << " labels\n";
    for (const auto& m : g.placed)
        out << "  " << m.label << ": " << (m.side == 'L' ? "left " : m.side == 'R' ? "right " : "")
            << hn::marker_part_name(m.part) << "\n";
    out << "landmarks  (alternatives in order, the first whose markers all exist is used)\n";
    std::size_t width = 0;
    for (const auto& l : g.profile.landmarks) width = std::max(width, l.name.size());
    for (const auto& l : g.profile.landmarks)
        out << "  " << l.name << std::string(width + 2 - l.name.size(), ' ') << alternatives_text(l) << "\n";
    if (!g.unplaced.empty()) {
        out << "not placed " << g.unplaced.size() << "\n";
        for (const auto& u : g.unplaced) out << "  " << u << "\n";
    }
    out << "checks\n";
    for (const auto& c : g.checks) out << "  " << c << "\n";
    for (const auto& c : g.corrections) out << "corrected  " << c << "\n";
    for (const auto& c : g.assumptions) out << "assumed    " << c << "\n";
    if (g.gaps.empty()) out << "result     the profile builds all " << hn::kHnElementCount << " HN elements\n";
    else out << "result     " << g.gaps.describe() << "\n";
    if (!g.checks_passed) out << "result     a standing-frame check failed (above): read the labels it names\n";
}

}  // namespace

void add_markerset_command(CLI::App& app) {
    auto* group = app.add_subcommand("markerset", "Marker-set profiles: guess one from a take's labels");
    group->require_subcommand(1);
    auto* cmd = group->add_subcommand("guess", "Guess a marker-set profile from a take's labels and check it on its "
                                               "standing frame");
    struct Args {
        std::string file, output, subject, name;
    };
    auto a = std::make_shared<Args>();
    cmd->add_option("TAKE", a->file, "marker take (C3D, TRC)")->required();
    cmd->add_option("-o,--output", a->output, "write the profile here (JSON; format: docs/hn-model.md, "
                                              "\"Marker-set profiles\"), to edit and pass with --markerset");
    cmd->add_option("--subject", a->subject, "the subject whose labels to use, in a take of several (labels "
                                             "prefixed NAME:; mimic inspect lists them)");
    cmd->add_option("--name", a->name, "the profile's name (default: the take's file name)");
    cmd->footer("Example: mimic markerset guess take.c3d -o lab.json && mimic hn take.c3d --markerset lab.json -o hn.csv");
    cmd->callback([a] {
        MarkerTake take = read_marker_file(a->file);
        take = hn::select_subject(std::move(take), a->subject);
        std::string name = a->name;
        if (name.empty()) {
            const auto slash = a->file.find_last_of('/');
            name = a->file.substr(slash == std::string::npos ? 0 : slash + 1);
            const auto dot = name.find_last_of('.');
            if (dot != std::string::npos && dot > 0) name = name.substr(0, dot);
        }
        const hn::MarkerSetGuess g = hn::guess_marker_set(take, name);
        std::ostringstream out;
        print_guess(g, take.marker_count(), out);
        if (!a->output.empty()) {
            write_file_atomically(a->output, [&](std::ostream& f) { f << g.profile_json; });
            out << "written    " << a->output << " (check it, then --markerset " << a->output << ")\n";
        }
        std::cout << out.str();
        if (!g.gaps.empty() || !g.checks_passed) throw ExitStatus{2};
    });
}

}  // namespace mimic::cli
