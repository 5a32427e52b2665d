#include "marker_set.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "formats/format_error.hpp"
#include "formats/text_file.hpp"
#include "src/core/embedded_samples.hpp"
#include "src/hn/virtual_points.hpp"

namespace mimic::hn {

namespace {

using nlohmann::json;

[[noreturn]] void bad_key(const std::string& source, const std::string& key, const std::string& expected) {
    throw FormatError(source, "key '" + key + "': expected " + expected);
}

std::vector<std::string> string_list(const json& j, const std::string& source, const std::string& key) {
    if (!j.is_array() || j.empty()) bad_key(source, key, "a non-empty list of marker names");
    std::vector<std::string> out;
    for (const auto& e : j) {
        if (!e.is_string() || e.get<std::string>().empty()) bad_key(source, key, "a list of marker names (strings)");
        out.push_back(e.get<std::string>());
    }
    return out;
}

std::string landmark_name(const json& j, const std::string& source, const std::string& key) {
    if (!j.is_string() || j.get<std::string>().empty()) bad_key(source, key, "a landmark name");
    return j.get<std::string>();
}

std::array<std::string, 2> landmark_pair(const json& j, const std::string& source, const std::string& key) {
    if (!j.is_array() || j.size() != 2) bad_key(source, key, "[from, to], two landmark names");
    return {landmark_name(j[0], source, key), landmark_name(j[1], source, key)};
}

// A profile is edited by hand: a misspelt key ("segmnets", "orthogonal") would otherwise be
// ignored silently and the profile would do something else than its author reads in it. Keys
// ending in "_notes" (and "notes") are comments.
void allow_only(const json& j, const std::string& source, const std::string& key,
                std::initializer_list<std::string_view> allowed) {
    for (const auto& item : j.items()) {
        const std::string& k = item.key();
        if (k == "notes" || (k.size() > 6 && k.compare(k.size() - 6, 6, "_notes") == 0)) continue;
        if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
        std::string list;
        for (const auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        throw FormatError(source, "key '" + (key.empty() ? k : key + "." + k) + "': unknown key, expected one of: " +
                                      list + " (or a comment: notes, *_notes)");
    }
}

HnRule parse_rule(const json& j, const std::string& source, const std::string& key) {
    if (!j.is_object()) bad_key(source, key, "an object such as {\"position\": \"head_centre\"}");
    allow_only(j, source, key, {"position", "ground_position", "direction", "orthogonal_to", "ground", "cross",
                                "arm_normal", "neutral"});
    int kinds = 0;
    for (const char* k : {"position", "ground_position", "direction", "cross", "arm_normal"}) kinds += j.contains(k);
    if (kinds > 1) bad_key(source, key, "one rule kind (position, ground_position, direction, cross or arm_normal), not " +
                                            std::to_string(kinds));
    if (!j.contains("direction") && (j.contains("orthogonal_to") || j.contains("ground")))
        bad_key(source, key, "orthogonal_to and ground only with a direction");
    HnRule r;
    if (j.contains("position")) {
        r.kind = HnRuleKind::position;
        r.landmarks[0] = landmark_name(j["position"], source, key + ".position");
    } else if (j.contains("ground_position")) {
        r.kind = HnRuleKind::ground_position;
        r.landmarks[0] = landmark_name(j["ground_position"], source, key + ".ground_position");
    } else if (j.contains("direction")) {
        r.kind = HnRuleKind::direction;
        auto p = landmark_pair(j["direction"], source, key + ".direction");
        r.landmarks[0] = p[0];
        r.landmarks[1] = p[1];
        if (j.contains("orthogonal_to")) {
            auto o = landmark_pair(j["orthogonal_to"], source, key + ".orthogonal_to");
            r.landmarks[2] = o[0];
            r.landmarks[3] = o[1];
            r.orthogonal = true;
        }
        if (j.contains("ground")) {
            if (!j["ground"].is_boolean()) bad_key(source, key + ".ground", "true or false");
            r.ground = j["ground"].get<bool>();
        }
    } else if (j.contains("cross")) {
        r.kind = HnRuleKind::cross;
        const json& c = j["cross"];
        if (!c.is_array() || c.size() != 2) bad_key(source, key + ".cross", "[[a_from, a_to], [b_from, b_to]]");
        auto a = landmark_pair(c[0], source, key + ".cross[0]");
        auto b = landmark_pair(c[1], source, key + ".cross[1]");
        r.landmarks = {a[0], a[1], b[0], b[1]};
    } else if (j.contains("arm_normal")) {
        r.kind = HnRuleKind::arm_normal;
        const json& a = j["arm_normal"];
        if (!a.is_array() || a.size() != 3) bad_key(source, key + ".arm_normal", "[shoulder, elbow, wrist] landmarks");
        for (int i = 0; i < 3; ++i) r.landmarks[std::size_t(i)] = landmark_name(a[std::size_t(i)], source, key + ".arm_normal");
    } else {
        bad_key(source, key, "one of position, ground_position, direction, cross, arm_normal");
    }
    if (j.contains("neutral")) {
        if (!j["neutral"].is_boolean()) bad_key(source, key + ".neutral", "true or false");
        r.neutral = j["neutral"].get<bool>();
        const bool has_lateral = r.kind == HnRuleKind::cross || (r.kind == HnRuleKind::direction && r.orthogonal);
        if (r.neutral && !has_lateral)
            bad_key(source, key + ".neutral", "only with a cross or a direction with orthogonal_to (a lateral axis)");
    }
    return r;
}

// "virtual": [{"name": "vHEAD", "from": [origin, x_toward, plane], "offset": [x, y, z]}, ...]. A list,
// not an object, because a point may use an earlier one and JSON objects keep no order. What the
// profile can check without a take is checked here; the labels are checked when it is bound
// (labels_with_virtual_points).
std::vector<VirtualPointDef> parse_virtual_points(const json& v, const std::string& source) {
    if (!v.is_array())
        bad_key(source, "virtual", "a list of {\"name\": ..., \"from\": [origin, x_toward, plane], \"offset\": [x, y, z]}");
    std::vector<VirtualPointDef> out;
    for (std::size_t k = 0; k < v.size(); ++k) {
        const std::string key = "virtual[" + std::to_string(k) + "]";
        const json& e = v[k];
        if (!e.is_object()) bad_key(source, key, "an object with name, from and offset");
        allow_only(e, source, key, {"name", "from", "offset"});
        VirtualPointDef d;
        if (!e.contains("name") || !e["name"].is_string() || e["name"].get<std::string>().empty())
            bad_key(source, key + ".name", "the virtual marker's name (a string)");
        d.name = e["name"].get<std::string>();
        for (const auto& earlier : out)
            if (earlier.name == d.name) bad_key(source, key + ".name", "a name no earlier virtual point has, not '" + d.name + "'");
        if (!e.contains("from")) bad_key(source, key + ".from", "three marker names [origin, x_toward, plane]");
        const auto from = string_list(e["from"], source, key + ".from");
        if (from.size() != 3)
            bad_key(source, key + ".from", "three marker names [origin, x_toward, plane], not " + std::to_string(from.size()));
        for (std::size_t i = 0; i < 3; ++i) {
            d.from[i] = from[i];
            if (from[i] == d.name) bad_key(source, key + ".from", "markers other than the point itself ('" + d.name + "')");
            for (std::size_t k2 = 0; k2 < i; ++k2)
                if (from[k2] == from[i])
                    bad_key(source, key + ".from", "three different markers (a frame needs three points; '" + from[i] +
                                                       "' is named twice, so the frame is degenerate)");
        }
        if (!e.contains("offset") || !e["offset"].is_array() || e["offset"].size() != 3)
            bad_key(source, key + ".offset", "[x, y, z] in metres in the frame of 'from'");
        for (std::size_t i = 0; i < 3; ++i) {
            const json& c = e["offset"][i];
            // nlohmann reads 1e999 as infinity: a number, but no place.
            if (!c.is_number() || !std::isfinite(c.get<double>()))
                bad_key(source, key + ".offset", "[x, y, z], three finite numbers of metres");
            d.offset[i] = c.get<double>();
        }
        if (e.contains("notes") && e["notes"].is_string()) d.notes = e["notes"].get<std::string>();
        out.push_back(std::move(d));
    }
    return out;
}

json parse_json(std::string_view text, const std::string& source) {
    try {
        return json::parse(text.begin(), text.end());
    } catch (const json::exception& e) {
        // parse_error, and out_of_range for a number beyond a double ("1e999"), which would
        // otherwise escape as a library error naming no file.
        std::string what = e.what();
        std::replace(what.begin(), what.end(), '\n', ' ');
        throw FormatError(source, "not valid JSON: " + what);
    }
}

// The default element rules (samples/markersets/hn_elements.json).
const json& default_elements() {
    static const json elements = [] {
        std::string_view text;
        if (!embedded_sample("markersets/hn_elements.json", text))
            throw FormatError("markersets/hn_elements.json", "built-in file missing from this build");
        return parse_json(text, "markersets/hn_elements.json").at("elements");
    }();
    return elements;
}

}  // namespace

const LandmarkDef* MarkerSetProfile::find_landmark(std::string_view landmark) const {
    for (const auto& l : landmarks)
        if (l.name == landmark) return &l;
    return nullptr;
}

MarkerSetProfile parse_marker_set(std::string_view json_text, const std::string& source) {
    const json j = parse_json(json_text, source);
    if (!j.is_object()) throw FormatError(source, "expected a JSON object with name, landmarks and elements");
    allow_only(j, source, "", {"name", "title", "head_top_offset_m", "landmarks", "elements", "segments", "placement",
                               "virtual"});
    MarkerSetProfile p;
    p.source = source;
    if (!j.contains("name") || !j["name"].is_string()) bad_key(source, "name", "a string");
    p.name = j["name"].get<std::string>();
    if (j.contains("title") && !j["title"].is_string()) bad_key(source, "title", "a string");
    p.title = j.value("title", p.name);
    if (j.contains("head_top_offset_m")) {
        if (!j["head_top_offset_m"].is_number()) bad_key(source, "head_top_offset_m", "a number of metres");
        p.head_top_offset_m = j["head_top_offset_m"].get<double>();
        if (p.head_top_offset_m < 0 || p.head_top_offset_m > 0.5)
            bad_key(source, "head_top_offset_m", "a distance between 0 and 0.5 m");
    }
    if (!j.contains("landmarks") || !j["landmarks"].is_object())
        bad_key(source, "landmarks", "an object: landmark name -> list of marker lists");
    for (const auto& [name, alts] : j["landmarks"].items()) {
        const std::string key = "landmarks." + name;
        if (!alts.is_array() || alts.empty()) bad_key(source, key, "a list of alternatives, each a list of marker names");
        LandmarkDef l;
        l.name = name;
        for (const auto& alt : alts) l.alternatives.push_back(string_list(alt, source, key));
        p.landmarks.push_back(std::move(l));
    }

    if (j.contains("segments")) {
        if (!j["segments"].is_object()) bad_key(source, "segments", "an object: segment name -> list of marker names");
        for (const auto& [name, markers] : j["segments"].items()) {
            SegmentDef s;
            s.name = name;
            s.markers = string_list(markers, source, "segments." + name);
            p.segments.push_back(std::move(s));
        }
    }

    if (j.contains("virtual")) p.virtual_points = parse_virtual_points(j["virtual"], source);

    // Defaults first, then the profile's own rules.
    std::array<bool, kHnElementCount> defined{};
    auto take_rules = [&](const json& elements, const std::string& where) {
        if (!elements.is_object()) bad_key(where, "elements", "an object: HN element -> rule");
        for (const auto& [name, rule] : elements.items()) {
            const HnElement e = hn_element_from_name(name);
            if (e == HnElement::count) bad_key(where, "elements." + name, "an HN element name (head_position, ...)");
            p.rules[std::size_t(e)] = parse_rule(rule, where, "elements." + name);
            defined[std::size_t(e)] = true;
        }
    };
    take_rules(default_elements(), "markersets/hn_elements.json");
    if (j.contains("elements")) take_rules(j["elements"], source);

    for (std::size_t e = 0; e < kHnElementCount; ++e) {
        if (!defined[e]) bad_key(source, "elements." + std::string(hn_element_name(HnElement(e))), "a rule");
        for (const auto& lm : p.rules[e].landmarks)
            if (!lm.empty() && !p.find_landmark(lm))
                throw FormatError(source, "element '" + std::string(hn_element_name(HnElement(e))) +
                                              "' uses landmark '" + lm + "', which 'landmarks' does not define");
    }
    return p;
}

MarkerSetProfile load_marker_set_file(const std::string& path) {
    return parse_marker_set(read_text_file(path, "marker-set profile"), path);
}

const std::vector<MarkerSetProfile>& builtin_marker_sets() {
    static const std::vector<MarkerSetProfile> sets = [] {
        std::vector<MarkerSetProfile> out;
        for (const auto& path : embedded_samples_in("markersets/")) {
            if (path == "markersets/hn_elements.json") continue;
            std::string_view text;
            embedded_sample(path, text);
            out.push_back(parse_marker_set(text, path));
            out.back().source = "built-in " + path;
        }
        return out;
    }();
    return sets;
}

MarkerSetProfile find_marker_set(const std::string& name_or_path) {
    for (const auto& p : builtin_marker_sets())
        if (p.name == name_or_path) return p;
    std::error_code ec;
    if (std::filesystem::is_regular_file(name_or_path, ec)) return load_marker_set_file(name_or_path);
    std::string names;
    for (const auto& p : builtin_marker_sets()) names += (names.empty() ? "" : ", ") + p.name;
    throw FormatError(name_or_path, "no such marker set (built-in: " + names + "; or give a profile JSON file)");
}

LabelsWithVirtual labels_with_virtual_points(const MarkerSetProfile& profile, const std::vector<std::string>& labels,
                                             const MeasuredLabels& measured, bool strict) {
    LabelsWithVirtual out{labels, measured};
    if (profile.virtual_points.empty()) return out;
    out.measured.resize(labels.size(), 1);  // empty `measured`: every label measured
    for (std::size_t k = 0; k < profile.virtual_points.size(); ++k) {
        const VirtualPointDef& v = profile.virtual_points[k];
        const std::string key = "virtual[" + std::to_string(k) + "]";
        bool ok = true;
        if (std::find(labels.begin(), labels.end(), v.name) != labels.end()) {
            if (strict)
                throw FormatError(profile.source, "key '" + key + ".name': '" + v.name +
                                                      "' is a label of the take; a virtual point needs a name of its own");
            ok = false;
        }
        for (const auto& src : v.from) {
            // Only the labels and the virtual points before this one: out.labels holds just those.
            const auto it = std::find(out.labels.begin(), out.labels.end(), src);
            if (it == out.labels.end()) {
                if (strict)
                    throw FormatError(profile.source, "key '" + key + ".from': '" + src +
                                                          "' is neither a label of the take nor an earlier virtual point");
                ok = false;
                continue;
            }
            ok = ok && out.measured[std::size_t(it - out.labels.begin())];
        }
        out.labels.push_back(v.name);
        out.measured.push_back(ok ? 1 : 0);
    }
    return out;
}

std::vector<MarkerSetMatch> rank_marker_sets(const std::vector<std::string>& take_labels,
                                             const std::vector<MarkerSetProfile>& profiles,
                                             const MeasuredLabels& take_measured) {
    std::vector<MarkerSetMatch> out;
    for (const auto& p : profiles) {
        const LabelsWithVirtual ext = labels_with_virtual_points(p, take_labels, take_measured, false);
        const auto& labels = ext.labels;
        const auto& measured = ext.measured;
        std::set<std::string> have, unmeasured;
        for (std::size_t i = 0; i < labels.size(); ++i) {
            if (i < measured.size() && !measured[i]) unmeasured.insert(labels[i]);
            else have.insert(labels[i]);
        }
        std::set<std::string> wanted;
        for (const auto& l : p.landmarks) wanted.insert(l.alternatives.front().begin(), l.alternatives.front().end());
        MarkerSetMatch m;
        m.profile = &p;
        m.total = wanted.size();
        for (const auto& w : wanted) {
            if (have.count(w)) {
                ++m.found;
                continue;
            }
            m.missing.push_back(w);
            if (unmeasured.count(w)) m.unmeasured.push_back(w);
        }
        out.push_back(std::move(m));
    }
    std::stable_sort(out.begin(), out.end(), [](const MarkerSetMatch& a, const MarkerSetMatch& b) {
        return a.score() > b.score();
    });
    return out;
}

std::string MarkerSetGaps::describe() const {
    std::string elems;
    for (const HnElement e : elements) elems += (elems.empty() ? "" : ", ") + std::string(hn_element_name(e));
    std::string lms;
    for (const auto& l : landmarks) lms += (lms.empty() ? "" : "; ") + l;
    const std::string which = elements.size() == kHnElementCount
                                  ? "none of the " + std::to_string(kHnElementCount) + " HN elements can be built"
                                  : std::to_string(elements.size()) + " of " + std::to_string(kHnElementCount) +
                                        " HN elements cannot be built (" + elems + ")";
    return which + ": landmarks not found: " + lms;
}

MarkerSetGaps marker_set_gaps(const MarkerSetProfile& profile, const std::vector<std::string>& take_labels,
                              const MeasuredLabels& take_measured) {
    const LabelsWithVirtual ext = labels_with_virtual_points(profile, take_labels, take_measured, false);
    const auto& labels = ext.labels;
    const auto& measured = ext.measured;
    auto is_virtual = [&](const std::string& m) {
        return std::any_of(profile.virtual_points.begin(), profile.virtual_points.end(),
                           [&](const VirtualPointDef& v) { return v.name == m; });
    };
    // A label that is never measured is not there (MeasuredLabels).
    std::set<std::string> have, unmeasured;
    for (std::size_t i = 0; i < labels.size(); ++i) {
        if (i < measured.size() && !measured[i]) unmeasured.insert(labels[i]);
        else have.insert(labels[i]);
    }
    auto found = [&](const LandmarkDef& l) {
        for (const auto& alt : l.alternatives)
            if (std::all_of(alt.begin(), alt.end(), [&](const std::string& m) { return have.count(m) > 0; })) return true;
        return false;
    };
    MarkerSetGaps gaps;
    std::set<std::string> named;
    for (std::size_t e = 0; e < kHnElementCount; ++e) {
        bool missing = false;
        for (const auto& name : profile.rules[e].landmarks) {
            if (name.empty()) continue;
            const LandmarkDef* l = profile.find_landmark(name);
            if (l && found(*l)) continue;
            missing = true;
            if (!l || !named.insert(name).second) continue;
            // Each landmark once, with what its first choice lacks: the markers a lab would add or
            // rename (the fallbacks are in the profile for whoever wants them).
            std::string lacking;
            bool placeholder = false;
            for (const auto& m : l->alternatives.front()) {
                if (have.count(m)) continue;
                // A guessed profile's "?LFHD": no label was read as that marker.
                placeholder = placeholder || m.front() == '?';
                lacking += (lacking.empty() ? "" : " ") + (m.front() == '?' ? m.substr(1) : m) +
                           (is_virtual(m)         ? " (virtual: a source missing)"
                            : unmeasured.count(m) ? " (never measured)"
                                                  : "");
            }
            gaps.landmarks.push_back(name + (placeholder ? " (no marker like " : " (") + lacking + ")");
        }
        if (missing) gaps.elements.push_back(HnElement(e));
    }
    return gaps;
}

std::optional<MarkerSetMatch> best_fitting_marker_set(const std::vector<std::string>& labels,
                                                      const std::vector<MarkerSetProfile>& profiles,
                                                      const MeasuredLabels& measured) {
    auto ranked = rank_marker_sets(labels, profiles, measured);
    if (ranked.empty() || ranked.front().score() < kMarkerSetMinMatch) return std::nullopt;
    return ranked.front();
}

int ResolvedMarkerSet::landmark_index(std::string_view landmark) const {
    for (std::size_t i = 0; i < profile.landmarks.size(); ++i)
        if (profile.landmarks[i].name == landmark) return int(i);
    return -1;
}

ResolvedMarkerSet resolve_marker_set(const MarkerSetProfile& profile, const std::vector<std::string>& take_labels,
                                     const std::string& file, const MeasuredLabels& take_measured) {
    // The virtual points are labels from here on, after the take's own (with_virtual_points
    // appends their trajectories in the same order).
    const LabelsWithVirtual ext = labels_with_virtual_points(profile, take_labels, take_measured, true);
    const auto& labels = ext.labels;
    const auto& measured = ext.measured;
    ResolvedMarkerSet r;
    r.profile = profile;
    auto label_of = [&](const std::string& name) {
        auto it = std::find(labels.begin(), labels.end(), name);
        return it == labels.end() ? -1 : int(it - labels.begin());
    };
    auto never_measured = [&](int i) { return i >= 0 && std::size_t(i) < measured.size() && !measured[std::size_t(i)]; };
    // A label that is never measured is as good as absent: a landmark bound to it would be missing
    // on every frame.
    auto index_of = [&](const std::string& name) {
        const int i = label_of(name);
        return never_measured(i) ? -1 : i;
    };

    for (const auto& l : profile.landmarks) {
        std::vector<int> chosen;
        for (std::size_t a = 0; a < l.alternatives.size() && chosen.empty(); ++a) {
            std::vector<int> idx;
            for (const auto& m : l.alternatives[a]) {
                const int i = index_of(m);
                if (i < 0) break;
                idx.push_back(i);
            }
            if (idx.size() == l.alternatives[a].size()) {
                chosen = idx;
                if (a > 0) {
                    std::string used, unmeasured;
                    for (const auto& m : l.alternatives[a]) used += (used.empty() ? "" : "+") + m;
                    std::vector<std::string> passed;  // never-measured labels of the alternatives before
                    for (std::size_t b = 0; b < a; ++b)
                        for (const auto& m : l.alternatives[b])
                            if (never_measured(label_of(m)) && std::find(passed.begin(), passed.end(), m) == passed.end())
                                passed.push_back(m);
                    for (const auto& m : passed) unmeasured += (unmeasured.empty() ? "" : " ") + m;
                    r.notes.push_back("landmark " + l.name + ": using " + used +
                                      (unmeasured.empty() ? " (first choice missing)"
                                                          : " (first choice missing: " + unmeasured +
                                                                " labelled but never measured)"));
                }
            }
        }
        r.landmark_markers.push_back(std::move(chosen));
    }

    for (std::size_t e = 0; e < kHnElementCount; ++e) {
        const HnRule& rule = profile.rules[e];
        auto& out = r.rules[e];
        out.kind = rule.kind;
        out.orthogonal = rule.orthogonal;
        out.ground = rule.ground;
        out.neutral = rule.neutral;
        for (std::size_t k = 0; k < 4; ++k)
            if (!rule.landmarks[k].empty()) out.landmark[k] = r.landmark_index(rule.landmarks[k]);
    }
    for (auto& n : virtual_point_notes(r, take_labels)) r.notes.push_back(std::move(n));
    const MarkerSetGaps gaps = marker_set_gaps(profile, take_labels, take_measured);
    if (!gaps.empty())
        throw FormatError(file, "marker set '" + profile.name + "' cannot build the HN model: " + gaps.describe() + ". " +
                                    kMarkerSetAdvice);
    return r;
}

}  // namespace mimic::hn
