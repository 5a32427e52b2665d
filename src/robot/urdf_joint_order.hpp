#pragma once
// The order in which a URDF file writes its <joint> elements. urdfdom keeps joints and child links
// in std::maps (sorted by name), so the tree it returns has lost it; robot exports (hrpsys .pos,
// OpenHRP) and users expect q in the file's order (HRP-2: RLEG_JOINT0..5, LLEG_JOINT0..5,
// CHEST_JOINT0..1, HEAD_JOINT0..1, RARM_JOINT0..5, RHAND_JOINT0, LARM..., LHAND_JOINT0).
#include <string>
#include <string_view>
#include <vector>

namespace mimic::robot {

/// Names of the <joint> elements that carry a type attribute (joint definitions; the <joint name>
/// references inside <transmission> have none), in file order, first occurrence only. XML
/// comments, CDATA sections and processing instructions are skipped; both quote styles accepted.
/// A light scan, not a parser: urdfdom has already validated the text.
std::vector<std::string> joint_names_in_file_order(std::string_view xml);

/// Each joint definition's name with the links of its <parent> and <child>, in file order.
struct UrdfJointLinks {
    std::string name, parent, child;
};
std::vector<UrdfJointLinks> joint_links_in_file_order(std::string_view xml);

/// What keeps the joints from forming a tree, before urdfdom sees the file (on a cycle urdfdom
/// refuses the file but leaks what it built): a joint whose parent is its child, a link that is the
/// child of two joints, or a cycle of joints, named. "" when none.
std::string joint_tree_problem(std::string_view xml);

}  // namespace mimic::robot
