#include "src/robot/urdf_summary.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "formats/format_error.hpp"
#include "formats/text_file.hpp"
#include "src/robot/urdf_joint_order.hpp"

namespace mimic::robot {

namespace {

const char* joint_type_name(int type) {
    switch (type) {
        case urdf::Joint::REVOLUTE: return "revolute";
        case urdf::Joint::CONTINUOUS: return "continuous";
        case urdf::Joint::PRISMATIC: return "prismatic";
        case urdf::Joint::FLOATING: return "floating";
        case urdf::Joint::PLANAR: return "planar";
        case urdf::Joint::FIXED: return "fixed";
        default: return "unknown";
    }
}

template <typename T>
const T* find_by_name(const std::vector<T>& items, std::string_view name) {
    const auto it = std::lower_bound(items.begin(), items.end(), name,
                                     [](const T& a, std::string_view n) { return a.name < n; });
    return it != items.end() && it->name == name ? &*it : nullptr;
}

}  // namespace

const UrdfLink* UrdfSummary::find_link(std::string_view name) const {
    return find_by_name(links, name);
}

const UrdfJoint* UrdfSummary::find_joint(std::string_view name) const {
    return find_by_name(joints, name);
}

std::string UrdfSummary::body_of(std::string_view name) const {
    const UrdfLink* link = find_link(name);
    // A fixed chain is finite (urdfdom refuses loops), so this walk ends at a body or the root.
    while (link != nullptr && link->fixed && !link->parent.empty()) link = find_link(link->parent);
    return link != nullptr ? link->name : std::string();
}

UrdfSummary summarize_urdf(const urdf::ModelInterface& model, const std::string& file) {
    UrdfSummary summary;
    summary.file = file;
    if (model.getRoot()) summary.root = model.getRoot()->name;

    std::vector<urdf::LinkSharedPtr> links;
    model.getLinks(links);
    for (const auto& link : links) {
        UrdfLink out;
        out.name = link->name;
        if (const auto parent = link->getParent()) out.parent = parent->name;
        if (const auto& joint = link->parent_joint) {
            out.parent_joint = joint->name;
            out.fixed = joint->type == urdf::Joint::FIXED;
            if (!out.fixed) {
                UrdfJoint j;
                j.name = joint->name;
                j.type = joint_type_name(joint->type);
                j.bounded = (joint->type == urdf::Joint::REVOLUTE ||
                             joint->type == urdf::Joint::PRISMATIC) &&
                            joint->limits != nullptr;
                if (j.bounded) {
                    j.lower = joint->limits->lower;
                    j.upper = joint->limits->upper;
                }
                summary.joints.push_back(std::move(j));
            }
        }
        summary.links.push_back(std::move(out));
    }
    auto by_name = [](const auto& a, const auto& b) { return a.name < b.name; };
    std::sort(summary.links.begin(), summary.links.end(), by_name);
    std::sort(summary.joints.begin(), summary.joints.end(), by_name);

    // Depths from the root, walking parents (a URDF tree has no loops; urdfdom checks that).
    for (auto& link : summary.links) {
        const UrdfLink* at = &link;
        while (at != nullptr && !at->parent.empty()) {
            ++link.depth;
            if (!at->fixed) ++link.moving_depth;
            at = summary.find_link(at->parent);
        }
    }
    return summary;
}

UrdfSummary read_urdf_summary(const std::string& path) {
    return parse_urdf_summary(read_text_file(path, "URDF file"), path);
}

UrdfSummary parse_urdf_summary(const std::string& xml, const std::string& file) {
    if (const std::string tree = robot::joint_tree_problem(xml); !tree.empty()) throw FormatError(file, tree);
    const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
    if (!model) throw FormatError(file, "not a valid URDF (urdfdom refused it)");
    return summarize_urdf(*model, file);
}

}  // namespace mimic::robot
