#include "marker_placement.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "formats/format_error.hpp"
#include "formats/text_file.hpp"
#include "src/core/embedded_samples.hpp"
#include "src/core/json_fields.hpp"

namespace mimic::hn {

namespace {

bool is_named_point(std::string_view name) {
    return skeleton_role_from_name(name) != SkeletonRole::count || name == "head_top" || name == "left_toe_tip" ||
           name == "right_toe_tip";
}

std::string point_name(const JsonField& f) {
    const std::string n = f.string("a skeleton point name");
    if (!is_named_point(n)) f.fail("a role (pelvis, chest, neck, head, left_shoulder, ...) or head_top, left_toe_tip, right_toe_tip");
    return n;
}

// Rest-pose position of a named point; the end sites fall back to their joint when the skeleton
// has none.
Eigen::Vector3d rest_point(const std::string& name, const SkeletonMap& map, const SkeletonPose& rest) {
    int j = -1;
    if (name == "head_top") j = map.head_top >= 0 ? map.head_top : map[SkeletonRole::head];
    else if (name == "left_toe_tip") j = map.left_toe_tip >= 0 ? map.left_toe_tip : map[SkeletonRole::left_toe];
    else if (name == "right_toe_tip") j = map.right_toe_tip >= 0 ? map.right_toe_tip : map[SkeletonRole::right_toe];
    else j = map[skeleton_role_from_name(name)];
    return rest.positions[std::size_t(j)];
}

}  // namespace

MarkerPlacement parse_marker_placement(std::string_view profile_json, const std::string& source) {
    const nlohmann::json j = parse_json_text(std::string(profile_json), source);
    const JsonField doc(source, "", j);
    doc.require_object("a marker-set profile object");
    MarkerPlacement p;
    p.source = source;
    p.marker_set = doc.at("name", "a string").string("a profile name");
    const auto placement = doc.find("placement");
    if (!placement)
        throw FormatError(source, "marker set '" + p.marker_set + "' has no 'placement' (where each marker sits on the body)");
    placement->require_object("an object: marker -> {on, at, offset}");
    for (const auto& [name, value] : placement->json().items()) {
        const JsonField m(source, "placement." + name, value);
        m.require_object("{\"on\": role, \"at\": point, \"offset\": [forward, left, up]}");
        m.allow_only({"on", "at", "offset", "parent_frame", "level"});
        PlacedMarker pm;
        pm.name = name;
        const JsonField on = m.at("on", "the role of the joint that carries the marker");
        pm.on = skeleton_role_from_name(on.string("a role"));
        if (pm.on == SkeletonRole::count) on.fail("a role (pelvis, chest, neck, head, left_shoulder, ...)");
        if (auto pf = m.find("parent_frame")) {
            if (!pf->json().is_boolean()) pf->fail("true or false");
            pm.parent_frame = pf->json().get<bool>();
        }
        if (auto lv = m.find("level")) {
            if (!lv->json().is_boolean()) lv->fail("true or false");
            pm.level = lv->json().get<bool>();
        }
        pm.at_a = std::string(skeleton_role_name(pm.on));
        if (auto at = m.find("at")) {
            if (at->json().is_array()) {
                if (at->json().size() != 3) at->fail("[point_a, point_b, t]");
                pm.at_a = point_name(JsonField(source, at->key() + "[0]", at->json()[0]));
                pm.at_b = point_name(JsonField(source, at->key() + "[1]", at->json()[1]));
                pm.at_t = JsonField(source, at->key() + "[2]", at->json()[2]).number(0.0, 1.0, "a fraction in [0, 1]");
            } else {
                pm.at_a = point_name(*at);
            }
        }
        if (auto off = m.find("offset")) pm.offset = off->vector3(0.5, "an offset in metres along forward, left, up:");
        p.markers.push_back(std::move(pm));
    }
    if (p.markers.empty()) throw FormatError(source, "key 'placement': no markers");
    return p;
}

MarkerPlacement find_marker_placement(const std::string& name_or_path) {
    for (const auto& path : embedded_samples_in("markersets/")) {
        std::string_view text;
        embedded_sample(path, text);
        const nlohmann::json j = parse_json_text(std::string(text), path);
        if (j.is_object() && j.contains("name") && j["name"] == name_or_path)
            return parse_marker_placement(text, "built-in " + path);
    }
    std::error_code ec;
    if (!std::filesystem::exists(name_or_path, ec))
        throw FormatError(name_or_path, "no such marker set (built-in: cmu41, plug_in_gait; or a profile JSON with 'placement')");
    return parse_marker_placement(read_text_file(name_or_path, "marker-set profile"), name_or_path);
}

std::vector<BoundMarker> bind_placement(const MarkerPlacement& placement, const SkeletonTake& take,
                                        const SkeletonMap& map) {
    const SkeletonPose rest = take.rest_pose();
    std::vector<BoundMarker> out;
    for (const PlacedMarker& m : placement.markers) {
        BoundMarker b;
        b.carrier = map[m.on];
        if (m.parent_frame) {
            const int parent = take.joint(std::size_t(b.carrier)).parent;
            if (parent < 0)
                throw FormatError(placement.source, "placement." + m.name + ": parent_frame of the root joint");
            b.carrier = parent;
        }
        Eigen::Vector3d at = rest_point(m.at_a, map, rest);
        if (!m.at_b.empty()) at = (1.0 - m.at_t) * at + m.at_t * rest_point(m.at_b, map, rest);
        if (m.level) {
            const Eigen::Vector3d up = map.rest_axes.col(2);
            at += (rest.positions[std::size_t(map[m.on])] - at).dot(up) * up;
        }
        const Eigen::Vector3d world = at + map.rest_axes * m.offset;
        const std::size_t c = std::size_t(b.carrier);
        b.local = rest.orientations[c].conjugate() * (world - rest.positions[c]);
        out.push_back(b);
    }
    return out;
}

}  // namespace mimic::hn
