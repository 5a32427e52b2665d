#include "src/retarget/robot_resolution.hpp"

#include <filesystem>
#include <string_view>

#include "formats/format_error.hpp"
#include "src/core/embedded_samples.hpp"
#include "src/retarget/robot_map_fit.hpp"
#include "src/robot/robot_map_guess.hpp"

namespace mimic::retarget {

namespace {

namespace fs = std::filesystem;

// The built-in map whose "urdf" has the file name of `urdf_path` (so a user's copy of the G1 URDF
// gets the G1 map); empty when none.
std::string builtin_map_for_urdf(const std::string& urdf_path) {
    const std::string name = fs::path(urdf_path).filename().string();
    for (const auto& p : embedded_samples_in("robots/")) {
        if (!p.ends_with(".map.json")) continue;
        const std::string robot = fs::path(p).filename().string();
        const robot::RobotMap map = robot::builtin_robot_map(robot.substr(0, robot.size() - 9));
        if (!map.urdf.empty() && fs::path(map.urdf).filename().string() == name) return map.robot;
    }
    return {};
}

}  // namespace

RobotSource locate_robot(const std::string& robot) {
    RobotSource source;
    if (fs::exists(robot)) {
        source.urdf = robot;
        source.builtin_map = builtin_map_for_urdf(robot);
        return source;
    }
    std::string names;
    bool known = false;
    for (const auto& p : embedded_samples_in("robots/")) {
        if (!p.ends_with(".map.json")) continue;
        const std::string name = fs::path(p).filename().string().substr(0, fs::path(p).filename().string().size() - 9);
        names += (names.empty() ? "" : ", ") + name;
        known = known || name == robot;
    }
    if (!known) throw FormatError(robot, "not a URDF file nor a built-in robot (built in: " + names + ")");
    const robot::RobotMap builtin = robot::builtin_robot_map(robot);
    std::string_view text;
    source.urdf = "samples/robots/" + builtin.urdf;
    if (!embedded_sample("robots/" + builtin.urdf, text))
        throw FormatError(robot, "only the map is built in: the robot's URDF " + builtin.urdf +
                                     " is not shipped with mimic; give that file as --robot (it gets the " + robot +
                                     " map from its name)");
    source.builtin_urdf = true;
    source.xml = std::string(text);
    source.builtin_map = robot;
    return source;
}

ResolvedRobot resolve_robot(const std::string& robot, const std::string& map_file) {
    ResolvedRobot r;
    r.source = locate_robot(robot);
    if (r.source.builtin_urdf) {
        r.model = robot::load_urdf_string(r.source.xml, r.source.urdf);
        r.summary = robot::parse_urdf_summary(r.source.xml, r.source.urdf);
    } else {
        // Meshes named package://NAME/... are looked up beside the URDF's folder (NAME/urdf/x.urdf).
        robot::UrdfOptions options;
        options.package_paths.push_back(fs::path(robot).parent_path().parent_path().string());
        r.model = robot::load_urdf_file(robot, options);
        r.summary = robot::read_urdf_summary(robot);
    }
    if (!map_file.empty()) {
        r.map = robot::load_robot_map(map_file, r.summary);
        r.map_origin = "given " + map_file;
    } else if (!r.source.builtin_map.empty()) {
        r.map = robot::builtin_robot_map(r.source.builtin_map);
        robot::check_robot_map(r.map, r.summary);
        r.map_origin = "built-in samples/robots/" + r.source.builtin_map + ".map.json";
    } else {
        robot::RobotMapGuess guess = robot::guess_robot_map(r.summary);
        const MapFit fit = fit_map_to_geometry(guess, r.model, r.summary);
        robot::check_robot_map(guess.map, r.summary);
        r.map = guess.map;
        r.map.robot = r.model.name;
        r.map_origin = "guessed from the link names and the geometry";
        r.guessed = true;
        r.name_matches = guess.matches;
        r.guess_lines = fit.lines;
        for (const auto& c : fit.corrections) r.guess_lines.push_back("corrected: " + c);
    }
    return r;
}

}  // namespace mimic::retarget
