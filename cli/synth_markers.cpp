// mimic synth-markers TAKE.bvh --markerset NAME -o take.trc|take.c3d [--noise-mm S] [--gaps SPEC]
// [--seed N] [--z-up] [--duration S]: virtual markers at the marker set's anatomical places on a skeleton take.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.hpp"
#include "formats/c3d_writer.hpp"
#include "formats/format_error.hpp"
#include "formats/marker_writers.hpp"
#include "formats/skeleton_reader.hpp"
#include "src/hn/synthetic_markers.hpp"

namespace mimic::cli {

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

void add_synth_markers_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("synth-markers", "Place virtual markers of a marker set on a skeleton take (BVH, FBX)");
    struct Args {
        std::string file, output, marker_set = "cmu41", skeleton, gaps;
        double noise_mm = 0.0, duration_s = 0.0;
        std::uint64_t seed = 1;
        bool z_up = false, keep_tpose = false;
    };
    auto a = std::make_shared<Args>();
    cmd->add_option("TAKE", a->file, "skeleton take: BVH or FBX")->required();
    cmd->add_option("-o,--output", a->output, "output file: .trc (mm) or .c3d (mm, float)")->required();
    cmd->add_option("--markerset", a->marker_set, "marker set with a placement: cmu41 (default), plug_in_gait, opensim_tutorial, or a profile JSON file "
                    "with a \"placement\" (format: docs/hn-model.md, \"Virtual markers\")");
    cmd->add_option("--skeleton", a->skeleton, "skeleton map: cmu_bvh or a JSON file; default: chosen from the joint names");
    cmd->add_option("--noise-mm", a->noise_mm, "Gaussian noise, standard deviation per coordinate in mm")
        ->check(CLI::Range(0.0, 100.0));
    cmd->add_option("--gaps", a->gaps, "samples to remove: MARKER:START:DURATION or random:COUNT:DURATION (s), comma-separated");
    cmd->add_option("--duration", a->duration_s,
                    "keep only the take's first S seconds (after the T-pose is dropped): a calm start of a take that later travels")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--seed", a->seed, "seed of the noise and the random gaps (default 1)");
    cmd->add_flag("--z-up", a->z_up, "write in a Z-up lab frame (BVH is Y-up): (x, y, z) -> (x, -z, y)");
    cmd->add_flag("--keep-tpose", a->keep_tpose, "keep the leading T-pose frame of CMU conversions");
    cmd->footer("Example: mimic synth-markers 01_01.bvh --markerset cmu41 --noise-mm 0.5 --gaps random:10:0.25 -o 01_01.trc");
    cmd->callback([a] {
        const bool trc = ends_with(a->output, ".trc"), c3d = ends_with(a->output, ".c3d");
        if (!trc && !c3d) throw FormatError(a->output, "output must end in .trc or .c3d");
        hn::SynthOptions options;
        options.noise_mm = a->noise_mm;
        options.seed = a->seed;
        if (!a->gaps.empty()) options.gaps = hn::parse_gap_spec(a->gaps);
        const hn::MarkerPlacement placement = hn::find_marker_placement(a->marker_set);

        SkeletonTake take = read_skeleton(a->file);
        if (!a->keep_tpose && drop_tpose_frame(take))
            std::cerr << "mimic synth-markers: dropped the leading T-pose frame (--keep-tpose keeps it)\n";
        if (a->duration_s > 0) {
            const auto frames = std::size_t(std::llround(a->duration_s * take.rate_hz())) + 1;
            if (frames < take.frame_count()) take = skeleton_frames(take, 0, frames);
        }
        const hn::SkeletonMap map = hn::map_skeleton(take, a->skeleton);
        for (const auto& n : map.notes) std::cerr << "mimic synth-markers: " << n << "\n";
        MarkerTake markers = hn::synthesize_markers(take, map, placement, options);
        if (a->z_up) {
            for (std::size_t i = 0; i + 2 < markers.positions().size(); i += 3) {
                double* p = markers.positions().data() + i;
                const double y = p[1];
                p[1] = -p[2];
                p[2] = y;
            }
        }
        if (trc) write_trc(markers, a->output);
        else write_c3d(markers, a->output);
        std::cerr << "mimic synth-markers: " << markers.marker_count() << " markers of " << placement.marker_set << ", "
                  << markers.frame_count() << " frames at " << markers.rate_hz() << " Hz written to " << a->output << "\n";
    });
}

}  // namespace mimic::cli
