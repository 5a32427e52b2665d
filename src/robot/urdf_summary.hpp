// UrdfSummary: the names and the tree of a URDF (links, their parents, which joints move and their
// ranges), without any kinematics. Robot maps are checked against it and guessed from it, so they
// need neither the kinematic model nor its solver.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace urdf {
class ModelInterface;
}

namespace mimic::robot {

struct UrdfLink {
    std::string name;
    std::string parent;        // empty for the root
    std::string parent_joint;  // the joint from `parent` to this link; empty for the root
    bool fixed = false;        // true when parent_joint is a fixed joint (a frame, not a body)
    int depth = 0;             // links between this one and the root
    int moving_depth = 0;      // moving joints between this link and the root
};

struct UrdfJoint {
    std::string name;
    std::string type;          // "revolute", "continuous", "prismatic", "floating", "planar"
    bool bounded = false;      // revolute and prismatic joints have a range
    double lower = 0.0;        // rad or m
    double upper = 0.0;
};

struct UrdfSummary {
    std::string file;              // for messages
    std::string root;              // the root link (the floating base)
    std::vector<UrdfLink> links;   // sorted by name
    std::vector<UrdfJoint> joints; // moving joints only, sorted by name

    const UrdfLink* find_link(std::string_view name) const;
    const UrdfJoint* find_joint(std::string_view name) const;
    // The link that carries `name` rigidly: `name` itself, or its first ancestor reached through a
    // moving joint (or the root). Empty when `name` is not a link.
    std::string body_of(std::string_view name) const;
};

// From a model parsed by urdfdom; `file` is used in messages.
UrdfSummary summarize_urdf(const urdf::ModelInterface& model, const std::string& file);
// Parses `path` with urdfdom; FormatError "FILE: cannot read the file" or "FILE: not a valid URDF".
UrdfSummary read_urdf_summary(const std::string& path);
// The same for URDF text in memory (e.g. the built-in samples/robots/hrp2.urdf).
UrdfSummary parse_urdf_summary(const std::string& xml, const std::string& file);

}  // namespace mimic::robot
