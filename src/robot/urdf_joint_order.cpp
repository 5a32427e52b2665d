#include "src/robot/urdf_joint_order.hpp"

#include <algorithm>
#include <cctype>
#include <map>

namespace mimic::robot {
namespace {

bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

// Value of attribute `key` inside the tag text [begin, end) (after the element name), or npos.
bool attribute(std::string_view tag, std::string_view key, std::string_view& value) {
    std::size_t i = 0;
    while (i < tag.size()) {
        while (i < tag.size() && is_space(tag[i])) ++i;
        const std::size_t name_begin = i;
        while (i < tag.size() && !is_space(tag[i]) && tag[i] != '=' && tag[i] != '/' && tag[i] != '>') ++i;
        const std::string_view name = tag.substr(name_begin, i - name_begin);
        while (i < tag.size() && is_space(tag[i])) ++i;
        if (i >= tag.size() || tag[i] != '=') {
            if (name.empty()) ++i;  // '/' or stray character
            continue;
        }
        ++i;
        while (i < tag.size() && is_space(tag[i])) ++i;
        if (i >= tag.size() || (tag[i] != '"' && tag[i] != '\'')) return false;
        const char quote = tag[i++];
        const std::size_t close = tag.find(quote, i);
        if (close == std::string_view::npos) return false;
        if (name == key) {
            value = tag.substr(i, close - i);
            return true;
        }
        i = close + 1;
    }
    return false;
}

// Calls `on_tag(tag)` for every tag of the markup (the text between '<' and '>'), skipping
// comments, CDATA sections and processing instructions.
template <class OnTag>
void for_each_tag(std::string_view xml, OnTag&& on_tag) {
    std::size_t at = 0;
    while ((at = xml.find('<', at)) != std::string_view::npos) {
        const std::string_view rest = xml.substr(at);
        // Skip the constructs whose text is not markup.
        const std::pair<std::string_view, std::string_view> skipped[] = {
            {"<!--", "-->"}, {"<![CDATA[", "]]>"}, {"<?", "?>"}};
        bool skip = false;
        for (const auto& [open, close] : skipped) {
            if (rest.substr(0, open.size()) == open) {
                const std::size_t end = xml.find(close, at + open.size());
                at = end == std::string_view::npos ? xml.size() : end + close.size();
                skip = true;
                break;
            }
        }
        if (skip) continue;
        const std::size_t tag_end = xml.find('>', at);
        if (tag_end == std::string_view::npos) break;
        on_tag(xml.substr(at + 1, tag_end - at - 1));
        at = tag_end + 1;
    }
}

// The attributes of an element tag named `element` ("joint attrs..."), or false.
bool element_attributes(std::string_view tag, std::string_view element, std::string_view& attrs) {
    if (tag.substr(0, element.size()) != element || tag.size() == element.size() || !is_space(tag[element.size()]))
        return false;
    attrs = tag.substr(element.size());
    return true;
}

}  // namespace

std::vector<std::string> joint_names_in_file_order(std::string_view xml) {
    std::vector<std::string> names;
    for (const UrdfJointLinks& j : joint_links_in_file_order(xml))
        if (std::find(names.begin(), names.end(), j.name) == names.end()) names.push_back(j.name);
    return names;
}

std::vector<UrdfJointLinks> joint_links_in_file_order(std::string_view xml) {
    std::vector<UrdfJointLinks> joints;
    bool inside = false;  // between a joint definition's start tag and its </joint>
    for_each_tag(xml, [&](std::string_view tag) {
        std::string_view attrs, value;
        if (inside) {
            if (tag.substr(0, 6) == "/joint") inside = false;
            else if (element_attributes(tag, "parent", attrs) && attribute(attrs, "link", value)) joints.back().parent = value;
            else if (element_attributes(tag, "child", attrs) && attribute(attrs, "link", value)) joints.back().child = value;
            return;
        }
        std::string_view name, type;
        if (!element_attributes(tag, "joint", attrs) || !attribute(attrs, "name", name) || !attribute(attrs, "type", type))
            return;
        joints.push_back({std::string(name), {}, {}});
        inside = tag.empty() || tag.back() != '/';
    });
    return joints;
}

std::string joint_tree_problem(std::string_view xml) {
    const std::vector<UrdfJointLinks> joints = joint_links_in_file_order(xml);
    std::map<std::string, const UrdfJointLinks*> parent_joint;  // child link -> the joint that carries it
    for (const UrdfJointLinks& j : joints) {
        if (j.parent.empty() || j.child.empty()) continue;  // urdfdom's own message names it
        if (j.parent == j.child) return "joint '" + j.name + "' has link '" + j.child + "' as both its parent and its child";
        const auto [it, inserted] = parent_joint.emplace(j.child, &j);
        if (!inserted)
            return "link '" + j.child + "' is the child of two joints, '" + it->second->name + "' and '" + j.name +
                   "': a URDF is a tree";
    }
    // Walk up from every link; a walk longer than the number of joints has met a cycle.
    for (const auto& [link, first] : parent_joint) {
        std::string path = first->name;
        std::string at = first->parent;
        for (std::size_t steps = 0; steps <= joints.size(); ++steps) {
            const auto up = parent_joint.find(at);
            if (up == parent_joint.end()) break;
            if (up->first == link) return "joints " + path + " form a cycle: a URDF is a tree";
            path += " -> " + up->second->name;
            at = up->second->parent;
        }
    }
    return "";
}

}  // namespace mimic::robot
