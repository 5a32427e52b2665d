// mimic hn FILE [--markerset NAME|FILE] [--height H] -o hn.csv|hn.json: the Humanoid Normalized
// model per frame, in the floor frame, scaled to a target height. FILE is a marker take (C3D, TRC)
// or a skeleton take (BVH, FBX: the model from its joints, src/hn/skeleton_hn.hpp). A marker take
// is cleaned first (cli/cleaning_args.hpp: --fill, --max-gap, --cutoff, --filter-order).
#include <iostream>
#include <memory>
#include <string>

#include "cli/cleaning_args.hpp"
#include "cli/commands.hpp"
#include "formats/capture_file.hpp"
#include "formats/format_error.hpp"
#include "formats/skeleton_reader.hpp"
#include "src/hn/hn_io.hpp"
#include "src/hn/hn_take.hpp"
#include "src/hn/skeleton_hn.hpp"

namespace mimic::cli {

void add_hn_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("hn", "Compute the Humanoid Normalized model of a marker or skeleton take");
    struct Args {
        std::string file, output, marker_set, subject;
        double height = 0.0;
        CleaningArgs cleaning;
    };
    auto a = std::make_shared<Args>();
    cmd->add_option("FILE", a->file, "marker take (C3D, TRC) or skeleton take (BVH, FBX)")->required();
    cmd->add_option("-o,--output", a->output, "output file: .csv or .json")->required();
    cmd->add_option("--markerset", a->marker_set,
                    "marker set: " + kMarkerSetHelp + "; default: chosen from the labels");
    cmd->add_option("--subject", a->subject, kSubjectHelp);
    cmd->add_option("--height", a->height, "scale positions to this height in metres (e.g. 1.539 for HRP-2); "
                                           "default: the performer's own size")
        ->check(CLI::Range(0.0, 5.0));
    add_cleaning_options(*cmd, a->cleaning);
    cmd->footer("Example: mimic hn take.c3d --height 1.539 -o hn.csv");
    cmd->callback([a, cmd] {
        const bool json = a->output.size() >= 5 && a->output.substr(a->output.size() - 5) == ".json";
        const bool csv = a->output.size() >= 4 && a->output.substr(a->output.size() - 4) == ".csv";
        if (!json && !csv) throw FormatError(a->output, "output must end in .csv or .json");
        hn::HumanTake human;
        if (detect_capture_kind(a->file) == CaptureKind::skeleton) {
            if (!a->marker_set.empty() || !a->subject.empty())
                throw FormatError(a->file, "--markerset and --subject are for marker takes; this is a skeleton take");
            if (a->cleaning.given(*cmd))
                throw FormatError(a->file, "the cleaning options are for marker takes; a skeleton take's joint centres "
                                           "have no gaps and no marker noise to clean");
            hn::SkeletonHnOptions options;
            options.calibration.target_height_m = a->height;
            human = hn::skeleton_human_take(read_skeleton(a->file), options);
        } else {
            hn::HumanOptions options;
            options.marker_set = a->marker_set;
            options.subject = a->subject;
            options.calibration.target_height_m = a->height;
            apply_cleaning_args(a->cleaning, options.cleaning);
            human = hn::build_human_take(read_marker_file(a->file), options);
        }
        if (json) hn::write_hn_json(human.hn, human.markers.rate_hz(), a->output, human.notes);
        else hn::write_hn_csv(human.hn, human.markers.rate_hz(), a->output);
        for (const auto& n : human.notes) std::cerr << "mimic hn: " << n << "\n";
        std::cerr << "mimic hn: " << human.hn.size() << " frames written to " << a->output << "\n";
    });
}

}  // namespace mimic::cli
