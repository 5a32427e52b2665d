#include "src/core/source_paths.hpp"
#include "src/robot/robot_map.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "formats/format_error.hpp"
#include "src/core/embedded_samples.hpp"
#include "src/core/json_fields.hpp"

namespace mimic::robot {

namespace {

constexpr const char* kLink = "a link name of the URDF";
constexpr double kMaxOffset = 2.0;  // m: no HN point is further than this from its link

std::string format_number(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

Eigen::Vector3d read_offset(const JsonField& element) {
    const auto offset = element.find("offset");
    return offset ? offset->vector3(kMaxOffset, "an offset in metres") : Eigen::Vector3d::Zero();
}

BodyElement read_body(const JsonField& root, const char* name) {
    const JsonField e = root.at(name, "an object {\"link\": ...}");
    e.require_object("an object {\"link\": ...}");
    e.allow_only({"link", "offset", "forward"});
    BodyElement out;
    out.link = e.at("link", kLink).string(kLink);
    out.offset = read_offset(e);
    if (const auto f = e.find("forward")) out.forward = f->direction("a direction");
    return out;
}

WristElement read_wrist(const JsonField& root, const char* name) {
    const JsonField e = root.at(name, "an object {\"link\": ...}");
    e.require_object("an object {\"link\": ...}");
    e.allow_only({"link", "offset", "forearm", "arm_normal"});
    WristElement out;
    out.link = e.at("link", kLink).string(kLink);
    out.offset = read_offset(e);
    const auto forearm = e.find("forearm");
    const auto normal = e.find("arm_normal");
    if (forearm) out.forearm = forearm->direction("a direction");
    if (normal) out.arm_normal = normal->direction("a direction");
    if (std::abs(out.forearm.dot(out.arm_normal)) > 1e-6) {
        (normal ? *normal : *forearm).fail("a direction perpendicular to 'forearm' ([0, 0, -1] "
                                           "by default) and 'arm_normal' ([0, 1, 0] by default)");
    }
    return out;
}

FootElement read_foot(const JsonField& root, const char* name) {
    const char* form = "an object {\"link\": ..., \"sole\": {...}}";
    const JsonField e = root.at(name, form);
    e.require_object(form);
    e.allow_only({"link", "sole"});
    FootElement out;
    out.link = e.at("link", kLink).string(kLink);
    const JsonField sole = e.at("sole", "an object {\"frame\" or \"offset\", \"length\", \"width\"}");
    sole.require_object("an object {\"frame\" or \"offset\", \"length\", \"width\"}");
    sole.allow_only({"frame", "offset", "length", "width", "center"});
    const auto frame = sole.find("frame");
    const auto offset = sole.find("offset");
    if (frame && offset) offset->fail("no 'offset' beside 'frame' (give one of the two)");
    if (frame) {
        out.sole.frame = frame->string("a frame name of the URDF");
    } else if (offset) {
        out.sole.offset = offset->vector3(kMaxOffset, "an offset in metres");
    } else {
        sole.fail("an object with 'frame' or 'offset'");
    }
    out.sole.length = sole.at("length", "a number of metres").number(0.01, 1.0, "a number of metres");
    out.sole.width = sole.at("width", "a number of metres").number(0.01, 1.0, "a number of metres");
    if (const auto c = sole.find("center")) out.sole.center = c->vector2(0.5, "a point in metres");
    return out;
}

StepLimits read_step_limits(const JsonField& root) {
    const char* form = "an object {\"max_length\", \"max_width\", \"max_height\"}";
    const JsonField e = root.at("step_limits", form);
    e.require_object(form);
    e.allow_only({"max_length", "max_width", "min_width", "max_height"});
    auto metres = [&](const char* key) {
        return e.at(key, "a number of metres").number(0.0, 2.0, "a number of metres");
    };
    StepLimits out;
    out.max_length = metres("max_length");
    out.max_width = metres("max_width");
    out.max_height = metres("max_height");
    if (const auto w = e.find("min_width")) {
        out.min_width = w->number(0.0, out.max_width, "a number of metres up to 'max_width'");
    }
    return out;
}

// The posture object: joint name -> angle.
void read_posture_object(const JsonField& posture, RobotMap& map) {
    posture.require_object("an object {\"JOINT\": angle in rad, ...}");
    for (const auto& item : posture.json().items()) {
        const JsonField angle(posture.file(), posture.key() + "." + item.key(), item.value());
        map.posture.emplace_back(item.key(), angle.number(-2 * std::numbers::pi, 2 * std::numbers::pi,
                                                          "an angle in radians"));
    }
    std::sort(map.posture.begin(), map.posture.end());
    map.posture_file = posture.file();
    map.posture_key = posture.key();
}

// Finds a posture file named by a map: its path for messages and its parsed text, or nullopt.
using PostureFinder =
    std::function<std::optional<std::pair<std::string, nlohmann::json>>(const std::string& name)>;

// "posture" is either the object itself or the name of a posture file beside the map (e.g.
// "hrp2.half_sitting.json") holding {"joints": {...}}, so a published posture has one home.
void read_posture(const JsonField& root, RobotMap& map, const PostureFinder& find_posture) {
    const JsonField posture =
        root.at("posture", "an object {\"JOINT\": angle, ...} or a posture file name");
    if (!posture.json().is_string()) {
        read_posture_object(posture, map);
        return;
    }
    const auto found = find_posture(posture.string("a posture file name"));
    if (!found) posture.fail("an object or the name of a posture file beside the map");
    const auto& [path, document] = *found;
    const JsonField file_root(path, "", document);
    file_root.require_object("an object {\"joints\": {...}}");
    file_root.allow_only({"robot", "name", "joints"});
    read_posture_object(file_root.at("joints", "an object {\"JOINT\": angle in rad, ...}"), map);
}

void check_link(const RobotMap& map, const UrdfSummary& urdf, const std::string& key,
                const std::string& link) {
    if (urdf.find_link(link) == nullptr) {
        throw FormatError(map.file, key_problem(key, kLink, quoted(link)));
    }
}

void check_sole(const RobotMap& map, const UrdfSummary& urdf, const std::string& element,
                const FootElement& foot) {
    if (foot.sole.frame.empty()) return;
    const std::string key = element + ".sole.frame";
    check_link(map, urdf, key, foot.sole.frame);
    // The sole frame must move with the foot: the foot link itself or a fixed child of it.
    if (urdf.body_of(foot.sole.frame) != urdf.body_of(foot.link)) {
        throw FormatError(map.file, key_problem(key, "a frame fixed to " + quoted(foot.link),
                                                quoted(foot.sole.frame)));
    }
}

void check_posture(const RobotMap& map, const UrdfSummary& urdf) {
    for (const auto& [name, angle] : map.posture) {
        const std::string key = map.posture_key + "." + name;
        const UrdfJoint* joint = urdf.find_joint(name);
        if (joint == nullptr) {
            throw FormatError(map.posture_file,
                              key_problem(key, "a moving joint of the URDF", quoted(name)));
        }
        constexpr double kTolerance = 1e-9;
        if (joint->bounded && (angle < joint->lower - kTolerance || angle > joint->upper + kTolerance)) {
            throw FormatError(map.posture_file,
                              key_problem(key, "an angle within the joint range [" +
                                                   format_number(joint->lower) + ", " +
                                                   format_number(joint->upper) + "] rad",
                                          format_number(angle)));
        }
    }
}

RobotMap parse_map_document(const nlohmann::json& document, const std::string& path,
                            const PostureFinder& find_posture) {
    const JsonField root(path, "", document);
    root.require_object("an object (a robot map, see docs/robot-map.md)");
    root.allow_only({"robot", "urdf", "height", "head", "chest", "waist", "left_wrist",
                     "right_wrist", "left_foot", "right_foot", "step_limits", "posture"});
    RobotMap map;
    map.file = path;
    map.robot = root.at("robot", "the robot's name").string("the robot's name");
    if (const auto urdf = root.find("urdf")) map.urdf = urdf->string("a URDF file name");
    map.height = root.at("height", "a number of metres").number(0.3, 4.0, "a number of metres");
    map.head = read_body(root, "head");
    map.chest = read_body(root, "chest");
    map.waist = read_body(root, "waist");
    map.left_wrist = read_wrist(root, "left_wrist");
    map.right_wrist = read_wrist(root, "right_wrist");
    map.left_foot = read_foot(root, "left_foot");
    map.right_foot = read_foot(root, "right_foot");
    map.step_limits = read_step_limits(root);
    read_posture(root, map, find_posture);
    return map;
}

}  // namespace

nlohmann::json robot_map_to_json(const RobotMap& map) {
    using nlohmann::json;
    auto v3 = [](const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); };
    auto body = [&](const BodyElement& e) {
        return json{{"link", e.link}, {"offset", v3(e.offset)}, {"forward", v3(e.forward)}};
    };
    auto wrist = [&](const WristElement& e) {
        return json{{"link", e.link}, {"offset", v3(e.offset)}, {"forearm", v3(e.forearm)}, {"arm_normal", v3(e.arm_normal)}};
    };
    auto foot = [&](const FootElement& e) {
        json sole{{"length", e.sole.length}, {"width", e.sole.width},
                  {"center", json::array({e.sole.center.x(), e.sole.center.y()})}};
        if (e.sole.frame.empty()) sole["offset"] = v3(e.sole.offset);
        else sole["frame"] = e.sole.frame;
        return json{{"link", e.link}, {"sole", sole}};
    };
    json posture = json::object();
    for (const auto& [joint, angle] : map.posture) posture[joint] = angle;
    json out{{"robot", map.robot},
             {"height", map.height},
             {"head", body(map.head)},
             {"chest", body(map.chest)},
             {"waist", body(map.waist)},
             {"left_wrist", wrist(map.left_wrist)},
             {"right_wrist", wrist(map.right_wrist)},
             {"left_foot", foot(map.left_foot)},
             {"right_foot", foot(map.right_foot)},
             {"step_limits",
              {{"max_length", map.step_limits.max_length},
               {"max_width", map.step_limits.max_width},
               {"min_width", map.step_limits.min_width},
               {"max_height", map.step_limits.max_height}}},
             {"posture", posture}};
    if (!map.urdf.empty()) out["urdf"] = std::filesystem::path(map.urdf).filename().string();
    return out;
}

RobotMap read_robot_map(const std::string& path) {
    return parse_robot_map(read_json_file(path), path);
}

RobotMap parse_robot_map(const nlohmann::json& document, const std::string& path) {
    const auto beside_map = [&path](const std::string& name)
        -> std::optional<std::pair<std::string, nlohmann::json>> {
        const std::string file =
            (std::filesystem::path(path).parent_path() / std::filesystem::path(name)).string();
        if (!std::filesystem::is_regular_file(file)) return std::nullopt;
        return std::pair{file, read_json_file(file)};
    };
    return parse_map_document(document, path, beside_map);
}

RobotMap builtin_robot_map(const std::string& name) {
    std::string_view text;
    if (!embedded_sample("robots/" + name + ".map.json", text)) {
        std::string known;
        for (const auto& p : embedded_samples_in("robots/")) {
            const std::string suffix = ".map.json";
            if (p.size() > suffix.size() && p.ends_with(suffix)) {
                known += (known.empty() ? "" : ", ") +
                         p.substr(7, p.size() - 7 - suffix.size());
            }
        }
        throw FormatError(name, "no built-in robot map of that name (built in: " + known + ")");
    }
    const std::string path = "samples/robots/" + name + ".map.json";
    const auto embedded = [](const std::string& posture)
        -> std::optional<std::pair<std::string, nlohmann::json>> {
        std::string_view posture_text;
        if (!embedded_sample("robots/" + posture, posture_text)) return std::nullopt;
        const std::string file = "samples/robots/" + posture;
        return std::pair{file, parse_json_text(std::string(posture_text), file)};
    };
    return parse_map_document(parse_json_text(std::string(text), path), path, embedded);
}

void check_robot_map(const RobotMap& map, const UrdfSummary& urdf) {
    check_link(map, urdf, "head.link", map.head.link);
    check_link(map, urdf, "chest.link", map.chest.link);
    check_link(map, urdf, "waist.link", map.waist.link);
    check_link(map, urdf, "left_wrist.link", map.left_wrist.link);
    check_link(map, urdf, "right_wrist.link", map.right_wrist.link);
    check_link(map, urdf, "left_foot.link", map.left_foot.link);
    check_link(map, urdf, "right_foot.link", map.right_foot.link);
    check_sole(map, urdf, "left_foot", map.left_foot);
    check_sole(map, urdf, "right_foot", map.right_foot);
    check_posture(map, urdf);
}

RobotMap load_robot_map(const std::string& path, const UrdfSummary& urdf) {
    RobotMap map = read_robot_map(path);
    check_robot_map(map, urdf);
    return map;
}

std::string robot_map_urdf_path(const RobotMap& map) {
    if (map.urdf.empty()) return {};
    const std::filesystem::path urdf(map.urdf);
    if (urdf.is_absolute()) return urdf.string();
    return (std::filesystem::path(map.file).parent_path() / urdf).string();
}

std::string builtin_robot_map_path(const std::string& name) {
    return samples_source_dir() + "/robots/" + name + ".map.json";
}

}  // namespace mimic::robot
