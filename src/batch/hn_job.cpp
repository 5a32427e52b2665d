#include "hn_job.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

#include "formats/capture_file.hpp"
#include "formats/format_error.hpp"
#include "src/batch/folder_profile.hpp"
#include "src/hn/hn_io.hpp"
#include "src/robot/robot_map.hpp"

namespace mimic::batch {

namespace {

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4f", v);
    return buf;
}

}  // namespace

BatchJob make_hn_job(const hn::HumanOptions& options) {
    BatchJob job;
    job.name = "hn";
    char height[64];
    std::snprintf(height, sizeof height, "%.6g m", options.calibration.target_height_m);
    job.config = std::string("height ") + (options.calibration.target_height_m > 0 ? height : "of the performer") +
                 ", marker set " + (options.marker_set.empty() ? "chosen per take (markerset.json beside it first)" : options.marker_set) +
                 (options.subject.empty() ? "" : ", subject " + options.subject) + ", " +
                 capture::describe_cleaning(options.cleaning);
    job.columns = {"marker_set", "marker_set_match", "performer_height_m", "scale"};
    job.accepts = [](const std::filesystem::path& f) { return has_marker_extension(f.string()); };
    job.run = [options](const std::string& input, const std::filesystem::path& folder) {
        MarkerTake take = read_marker_file(input);
        const std::string warnings = joined_warnings(take);
        const hn::HumanTake human = hn::build_human_take(std::move(take), options_for_take(options, input));
        hn::write_hn_csv(human.hn, human.markers.rate_hz(), (folder / "hn.csv").string());
        hn::write_hn_json(human.hn, human.markers.rate_hz(), (folder / "hn.json").string(), human.notes);
        TakeOutcome o;
        o.frames = human.hn.size();
        o.seconds = human.markers.duration_s();
        o.message = warnings;
        o.values = {human.marker_set.profile.name, number(human.marker_set_match),
                    number(human.calibration.performer_height_m), number(human.calibration.scale)};
        return o;
    };
    return job;
}

double robot_height_for_hn(const std::string& robot) {
    if (lower_extension(robot) == ".urdf")
        throw FormatError(robot, "the hn job scales takes to the robot's height: give a built-in robot "
                                 "(hrp2, g1, h1) or its map file, a URDF alone does not say it");
    const robot::RobotMap map = std::filesystem::is_regular_file(robot) ? robot::read_robot_map(robot) : robot::builtin_robot_map(robot);
    if (!(map.height > 0)) throw FormatError(robot, "the robot map gives no height to scale the takes to");
    return map.height;
}

}  // namespace mimic::batch
