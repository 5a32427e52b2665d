// mimic robot inspect ROBOT [--map FILE] [--json] [--frames]: what a humanoid model holds (DoF,
// joints and limits, mass, height), the robot map that binds it to the HN model (built-in, given,
// or guessed from link names and geometry, resolve_robot), anything suspicious, and with --frames
// every link's frame at the reference posture.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "formats/atomic_file.hpp"
#include "formats/format_error.hpp"
#include "src/robot/configuration.hpp"
#include "src/robot/forward_kinematics.hpp"
#include "src/robot/center_of_mass.hpp"
#include "src/robot/robot_data.hpp"
#include "src/robot/robot_map.hpp"
#include "src/retarget/robot_resolution.hpp"
#include "src/robot/robot_model.hpp"
#include "src/robot/urdf_validity.hpp"

namespace mimic::cli {

using namespace mimic::robot;  // RobotModel, RobotData, kinematics

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

struct Inspection {
    RobotModel model;
    std::string urdf_path;
    robot::RobotMap map;
    std::string map_origin;  // resolve_robot's: "built-in ...", "given FILE" or "guessed ..."
    std::vector<std::string> map_matches;  // a guessed map: the name guess, then the geometry's
    std::vector<std::string> map_fit;
    std::vector<std::string> suspicious;
    double origin_extent_z = 0.0;  // top link origin minus lowest link origin at q = 0
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    // Every link at the reference posture (the map's posture, base at the origin): what a map's
    // offsets and axes are written in.
    struct LinkFrame {
        std::string name, body;
        SE3 pose;
    };
    std::vector<LinkFrame> frames;
};

Inspection inspect_robot(const std::string& robot, const std::string& map_file) {
    Inspection in;
    const retarget::RobotSource source = retarget::locate_robot(robot);
    in.urdf_path = source.urdf;
    // A broken file is refused like everywhere else, but with every problem listed, not only the
    // first: the user fixes them in one pass.
    if (!source.builtin_urdf) {
        if (const std::vector<std::string> problems = urdf_file_problems(in.urdf_path); !problems.empty()) {
            for (const std::string& p : problems) std::cerr << "mimic: error: " << FormatError(in.urdf_path, p).what() << "\n";
            throw ExitStatus{2};
        }
    }
    retarget::ResolvedRobot r = retarget::resolve_robot(robot, map_file);
    in.model = std::move(r.model);
    in.map = std::move(r.map);
    in.map_origin = r.map_origin;
    in.map_matches = std::move(r.name_matches);
    in.map_fit = std::move(r.guess_lines);
    const robot::UrdfSummary& summary = r.summary;

    // A link on a fixed joint (sole, wrist or IMU frame) normally has no inertia: not suspicious.
    for (const auto& w : in.model.warnings) {
        bool fixed_frame = false;
        for (const auto& l : summary.links)
            if (l.fixed && w.rfind("link '" + l.name + "' has no <inertial>", 0) == 0) fixed_frame = true;
        if (!fixed_frame) in.suspicious.push_back(w);
    }
    for (const auto& j : in.model.joints) {
        // lower > upper never gets here (urdf_validity refuses it); lower == upper is a locked joint.
        if (j.type != "continuous" && !(j.upper > j.lower)) in.suspicious.push_back("joint " + j.name + ": zero-width range");
        if (!(j.velocity > 0)) in.suspicious.push_back("joint " + j.name + ": no velocity limit");
        if (!(j.effort > 0)) in.suspicious.push_back("joint " + j.name + ": no effort limit");
    }
    for (const auto& b : in.model.bodies)
        if (b.name.empty()) in.suspicious.push_back("a body without a name");

    RobotData data(in.model);
    Eigen::VectorXd q = neutral_configuration(in.model);
    forward_kinematics(in.model, data, q);
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& f : data.oMf) lo = std::min(lo, f.p.z()), hi = std::max(hi, f.p.z());
    in.origin_extent_z = hi - lo;
    in.com = center_of_mass(in.model, data);
    for (const auto& [name, angle] : in.map.posture) q[in.model.joints[std::size_t(in.model.joint_index(name))].iq] = angle;
    forward_kinematics(in.model, data, q);
    for (std::size_t f = 0; f < in.model.frames.size(); ++f) {
        const Frame& fr = in.model.frames[f];
        in.frames.push_back({fr.name, in.model.bodies[std::size_t(fr.body)].name, data.oMf[f]});
    }
    std::sort(in.frames.begin(), in.frames.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
    return in;
}

std::string vec(const Eigen::Vector3d& v) {
    char b[80];
    std::snprintf(b, sizeof b, "[%6.3f %6.3f %6.3f]", v.x() + 0.0, v.y() + 0.0, v.z() + 0.0);
    return b;
}

nlohmann::json to_json(const Inspection& in, bool frames) {
    nlohmann::json j;
    j["robot"] = in.model.name;
    j["urdf"] = in.urdf_path;
    j["dof"] = in.model.num_joints();
    j["nq"] = in.model.nq;
    j["nv"] = in.model.nv;
    j["mass_kg"] = in.model.total_mass;
    j["link_origin_extent_z_m"] = in.origin_extent_z;
    nlohmann::json joints = nlohmann::json::array();
    for (const auto& jt : in.model.joints)
        joints.push_back({{"name", jt.name}, {"type", jt.type}, {"lower", jt.lower}, {"upper", jt.upper},
                          {"velocity", jt.velocity}, {"effort", jt.effort}});
    j["joints"] = joints;
    j["map"] = {{"origin", in.map_origin},
                {"height_m", in.map.height},
                {"head", in.map.head.link},
                {"chest", in.map.chest.link},
                {"waist", in.map.waist.link},
                {"left_wrist", in.map.left_wrist.link},
                {"right_wrist", in.map.right_wrist.link},
                {"left_foot", in.map.left_foot.link},
                {"right_foot", in.map.right_foot.link},
                {"matches", in.map_matches},
                {"fit", in.map_fit}};
    if (frames) {
        nlohmann::json f = nlohmann::json::array();
        auto arr = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
        for (const auto& fr : in.frames)
            f.push_back({{"name", fr.name}, {"body", fr.body}, {"origin", arr(fr.pose.p)}, {"x", arr(fr.pose.R.col(0))},
                         {"y", arr(fr.pose.R.col(1))}, {"z", arr(fr.pose.R.col(2))}});
        j["frames"] = f;
    }
    j["suspicious"] = in.suspicious;
    return j;
}

void print(const Inspection& in, bool frames, std::ostream& out) {
    out << "robot      " << in.model.name << "  (" << in.urdf_path << ")\n";
    out << "dof        " << in.model.num_joints() << " actuated joints + 6 floating base (nq " << in.model.nq
        << ", nv " << in.model.nv << ")\n";
    out << "mass       " << in.model.total_mass << " kg\n";
    out << "extent     " << std::fixed << std::setprecision(3) << in.origin_extent_z
        << " m between the highest and lowest link origins at q = 0\n";
    out << "joints     name, range (deg), velocity (rad/s), effort (N m)\n";
    for (const auto& j : in.model.joints) {
        out << "  " << std::left << std::setw(28) << j.name << std::right;
        if (j.type == "continuous") out << "   continuous     ";
        else out << std::setw(8) << std::setprecision(1) << j.lower * kDeg << " " << std::setw(8) << j.upper * kDeg;
        out << std::setw(8) << std::setprecision(2) << j.velocity << std::setw(9) << std::setprecision(1) << j.effort << "\n";
    }
    out.unsetf(std::ios::floatfield);
    out << std::setprecision(6) << "map        " << in.map_origin << "\n";
    if (in.map.height > 0) out << "  height " << in.map.height << " m\n";
    out << "  head " << in.map.head.link << ", chest " << in.map.chest.link << ", waist " << in.map.waist.link << "\n";
    out << "  wrists " << in.map.left_wrist.link << " / " << in.map.right_wrist.link << ", feet "
        << in.map.left_foot.link << " / " << in.map.right_foot.link << "\n";
    for (const auto& m : in.map_matches) out << "  " << m << "\n";
    for (const auto& m : in.map_fit) out << "  " << m << "\n";
    if (frames) {
        out << "frames     every link at the reference posture (the map's posture, base at the origin), world axes:\n"
               "           origin (m), then where the link's x, y and z axes point; [on the moving link]\n";
        for (const auto& f : in.frames) {
            out << "  " << std::left << std::setw(28) << f.name << std::right << " " << vec(f.pose.p) << "  x "
                << vec(f.pose.R.col(0)) << " y " << vec(f.pose.R.col(1)) << " z " << vec(f.pose.R.col(2));
            if (f.body != f.name) out << "  [on " << f.body << "]";
            out << "\n";
        }
    }
    if (in.suspicious.empty()) out << "suspicious nothing\n";
    for (const auto& s : in.suspicious) out << "suspicious " << s << "\n";
}

}  // namespace

void add_robot_command(CLI::App& app) {
    auto* robot = app.add_subcommand("robot", "Robot models: inspect a URDF humanoid and its map");
    robot->require_subcommand(1);
    auto* cmd = robot->add_subcommand("inspect", "Describe a robot: DoF, joints and limits, mass, map, problems");
    struct Args {
        std::string robot, map;
        std::string write_map;
        bool json = false, frames = false;
    };
    auto a = std::make_shared<Args>();
    cmd->add_option("ROBOT", a->robot, "built-in robot name (hrp2) or a URDF file")->required();
    cmd->add_option("--map", a->map, "robot map JSON (default: the built-in one, or a guess from link names and geometry)");
    cmd->add_flag("--json", a->json, "print one JSON object");
    cmd->add_option("--write-map", a->write_map,
                    "write the map (the guess, when no map is given or built in) to this JSON file, to edit and pass "
                    "as --map (docs/robot-map.md)");
    cmd->add_flag("--frames", a->frames,
                  "also list every link's origin and axes at the reference posture (what a map's offsets and "
                  "directions are written in)");
    cmd->footer("Example: mimic robot inspect hrp2\n         mimic robot inspect g1.urdf --map g1.map.json --json");
    cmd->callback([a] {
        const Inspection in = inspect_robot(a->robot, a->map);
        std::ostringstream out;
        if (a->json) out << to_json(in, a->frames).dump(2) << "\n";
        else print(in, a->frames, out);
        std::cout << out.str();
        if (!a->write_map.empty()) {
            const std::string text = robot::robot_map_to_json(in.map).dump(2) + "\n";
            write_file_atomically(a->write_map, [&text](std::ostream& o) { o << text; });
        }
    });
}

}  // namespace mimic::cli
