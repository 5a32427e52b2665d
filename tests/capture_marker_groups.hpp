// Rigid segment groups of the CMU 41-marker set and of Vicon Plug-in Gait (REFERENCE.md
// section 8), as the built-in marker-set profiles define them ("segments" in
// samples/markersets/*.json): head, thorax, pelvis, and per side upper arm, forearm, hand, thigh,
// shank, foot; a joint marker (ELB, WRA/WRB, KNE, ANK) sits on both segments it joins.
#pragma once

#include <string>

#include "src/capture/rigid_segment_fill.hpp"
#include "src/hn/marker_set.hpp"

namespace mimic::test {

inline capture::SegmentGroups profile_segment_groups(const std::string& marker_set) {
    capture::SegmentGroups out;
    for (const auto& s : hn::find_marker_set(marker_set).segments) out.push_back(s.markers);
    return out;
}

inline std::vector<std::string> profile_segment_names(const std::string& marker_set) {
    std::vector<std::string> out;
    for (const auto& s : hn::find_marker_set(marker_set).segments) out.push_back(s.name);
    return out;
}

// CMU (41): pelvis on the waist markers, RBAC on the back, SHN on the shank, MT5 on the foot.
inline capture::SegmentGroups cmu41_segment_groups() { return profile_segment_groups("cmu41"); }

// Plug-in Gait (39): pelvis on the iliac spines, RBAK on the back, TIB on the shank.
inline capture::SegmentGroups plug_in_gait_segment_groups() { return profile_segment_groups("plug_in_gait"); }

}  // namespace mimic::test
