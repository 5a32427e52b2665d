#include "c3d_labels.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

namespace mimic::c3d {

namespace {

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// "M012", "Marker3", "POINT7", "V5", "12", "uname*3": names a system gives a point it could not name.
bool is_generic_label(const std::string& label) {
    if (label.empty()) return true;
    std::size_t digits = label.size();
    while (digits > 0 && std::isdigit(static_cast<unsigned char>(label[digits - 1]))) --digits;
    if (digits == label.size()) return false;  // no trailing number
    const std::string stem = lower(label.substr(0, digits));
    return stem.empty() || stem == "m" || stem == "marker" || stem == "point" || stem == "pt" || stem == "v" ||
           stem == "uname*" || stem == "unnamed" || stem == "unlabeled" || stem == "unlabelled";
}

bool looks_like_label(const std::string& s) {
    if (s.empty() || s.size() > 64) return false;
    return std::none_of(s.begin(), s.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
}

std::string prefix_of(const std::string& label) {
    const auto colon = label.find(':');
    return colon == std::string::npos || colon == 0 ? std::string() : label.substr(0, colon + 1);
}

// Labels of the computed-point groups, with the kind each gives.
std::map<std::string, std::string> computed_names(const Parameters& params) {
    std::vector<std::pair<std::string, std::string>> groups = {
        {"ANGLES", "angle"}, {"FORCES", "force"}, {"MOMENTS", "moment"},
        {"POWERS", "power"}, {"SCALARS", "scalar"}, {"MODELED_MARKERS", "modeled"}};
    // POINT:TYPE_GROUPS: pairs (group parameter, singular), e.g. ("ANGLES", "ANGLE").
    const auto type_groups = params.strings("POINT", "TYPE_GROUPS");
    for (std::size_t i = 0; i + 1 < type_groups.size(); i += 2) {
        if (type_groups[i].empty() || type_groups[i] == "MARKERS" || type_groups[i] == "LABELS") continue;
        const bool known = std::any_of(groups.begin(), groups.end(), [&](const auto& g) { return g.first == type_groups[i]; });
        if (!known) groups.emplace_back(type_groups[i], lower(type_groups[i + 1]));
    }
    std::map<std::string, std::string> kinds;
    for (const auto& [parameter, kind] : groups)
        for (const auto& name : params.strings("POINT", parameter))
            if (!name.empty()) kinds.emplace(name, kind);
    return kinds;
}

void strip_subject_prefix(const Parameters& params, PointRoles& roles, std::vector<std::string>& warnings) {
    std::set<std::string> prefixes;
    bool all_prefixed = true;
    for (const auto& n : roles.names) {
        if (n.empty() || n[0] == '*') continue;
        const std::string p = prefix_of(n);
        if (p.empty()) all_prefixed = false;
        else prefixes.insert(p);
    }
    std::string prefix;
    if (all_prefixed && prefixes.size() == 1) prefix = *prefixes.begin();
    const auto declared = params.strings("SUBJECTS", "LABEL_PREFIXES");
    if (prefix.empty() && declared.size() == 1 && !declared[0].empty() && prefixes.count(declared[0])) prefix = declared[0];
    if (prefix.empty()) {
        if (prefixes.size() > 1) {
            std::string list;
            for (const auto& p : prefixes) list += (list.empty() ? "" : ", ") + p;
            warnings.push_back("labels carry several subject prefixes (" + list + "); kept in the labels");
        }
        return;
    }
    for (auto& n : roles.names)
        if (n.compare(0, prefix.size(), prefix) == 0 && n.size() > prefix.size()) n = n.substr(prefix.size());
    roles.subject_prefix = prefix;
    roles.subject = prefix.substr(0, prefix.size() - 1);
}

void mark_segment_quartets(PointRoles& roles) {
    const auto& n = roles.names;
    for (std::size_t i = 0; i + 4 <= n.size(); ++i) {
        const std::string& first = n[i];
        if (first.size() < 2) continue;
        const std::string stem = first.substr(0, first.size() - 1);
        bool quartet = true;
        const char suffix[4] = {'O', 'A', 'L', 'P'};
        for (std::size_t k = 0; k < 4 && quartet; ++k)
            quartet = roles.kinds[i + k].empty() && n[i + k].size() == first.size() &&
                      n[i + k].compare(0, stem.size(), stem) == 0 && n[i + k].back() == suffix[k];
        if (!quartet) continue;
        for (std::size_t k = 0; k < 4; ++k) roles.kinds[i + k] = "segment";
        i += 3;
    }
}

}  // namespace

bool is_position_kind(const std::string& kind) {
    return kind == "modeled" || kind == "unlabelled" || kind == "segment";
}

PointRoles classify_points(const Parameters& params, std::size_t point_count, std::vector<std::string>& warnings) {
    PointRoles roles;
    std::vector<std::string> labels = params.strings("POINT", "LABELS");
    std::vector<std::string> descriptions = params.strings("POINT", "DESCRIPTIONS");
    const bool any_label = std::any_of(labels.begin(), labels.begin() + std::ptrdiff_t(std::min(labels.size(), point_count)),
                                       [](const std::string& s) { return !s.empty(); });
    const bool any_description = std::any_of(descriptions.begin(), descriptions.end(), looks_like_label);
    if (!any_label && !any_description) return roles;

    labels.resize(point_count);
    descriptions.resize(point_count);
    // Cortex: generic or empty labels, real names in the descriptions.
    std::set<std::string> seen_descriptions;
    std::size_t replaced = 0;
    for (std::size_t i = 0; i < point_count; ++i) {
        if (!is_generic_label(labels[i]) || !looks_like_label(descriptions[i])) continue;
        if (!seen_descriptions.insert(descriptions[i]).second) continue;
        labels[i] = descriptions[i];
        ++replaced;
    }
    roles.labels_from_descriptions = replaced > 0;
    if (replaced > 0) warnings.push_back(std::to_string(replaced) + " labels taken from POINT:DESCRIPTIONS (generic or empty POINT:LABELS)");

    std::size_t unnamed = 0;
    for (std::size_t i = 0; i < point_count; ++i)
        if (labels[i].empty()) labels[i] = numbered("*", i + 1), ++unnamed;
    if (unnamed > 0) warnings.push_back(std::to_string(unnamed) + " points have no label; named *<index> and kept as unlabelled");

    roles.names = std::move(labels);
    roles.descriptions = std::move(descriptions);
    roles.kinds.assign(point_count, "");
    strip_subject_prefix(params, roles, warnings);

    const auto kinds = computed_names(params);
    for (std::size_t i = 0; i < point_count; ++i) {
        auto it = kinds.find(roles.names[i]);
        if (it == kinds.end() && !roles.subject_prefix.empty()) it = kinds.find(roles.subject_prefix + roles.names[i]);
        if (it != kinds.end()) roles.kinds[i] = it->second;
        else if (roles.names[i][0] == '*') roles.kinds[i] = "unlabelled";
    }
    mark_segment_quartets(roles);

    // Marker names must be unique for MarkerTake::find; rename repeats rather than lose data.
    std::map<std::string, int> uses;
    std::size_t renamed = 0;
    for (std::size_t i = 0; i < point_count; ++i) {
        int& n = uses[roles.names[i]];
        if (++n > 1) roles.names[i] += numbered("#", std::uint64_t(n)), ++renamed;
    }
    if (renamed > 0) warnings.push_back(std::to_string(renamed) + " repeated point labels renamed <label>#<n>");
    return roles;
}

}  // namespace mimic::c3d
