// Rigid segment groups of the CMU 41-marker set and of Vicon Plug-in Gait (REFERENCE.md
// section 8), for the rigid-segment fill tests until the marker-set profiles (samples/) carry
// them. A joint marker (ELB, WRA/WRB, KNE, ANK) sits on both segments it joins.
#pragma once

#include <string>

#include "src/capture/rigid_segment_fill.hpp"

namespace mimic::test {

inline capture::SegmentGroups sided(const capture::SegmentGroups& one_side) {
    capture::SegmentGroups out;
    for (const char* side : {"L", "R"})
        for (const auto& group : one_side) {
            std::vector<std::string> g;
            for (const auto& name : group) g.push_back(side + name);
            out.push_back(g);
        }
    return out;
}

inline capture::SegmentGroups join(capture::SegmentGroups a, const capture::SegmentGroups& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

// CMU (41): pelvis on the waist markers, RBAC on the back, SHN on the shank, MT5 on the foot.
inline capture::SegmentGroups cmu41_segment_groups() {
    return join({{"LFHD", "RFHD", "LBHD", "RBHD"},
                 {"C7", "T10", "CLAV", "STRN", "RBAC"},
                 {"LFWT", "RFWT", "LBWT", "RBWT"}},
                sided({{"SHO", "UPA", "ELB"},
                       {"ELB", "FRM", "WRA", "WRB"},
                       {"WRA", "WRB", "FIN"},
                       {"THI", "KNE"},
                       {"KNE", "SHN", "ANK"},
                       {"ANK", "HEE", "TOE", "MT5"}}));
}

// Plug-in Gait (39): pelvis on the iliac spines, RBAK on the back, TIB on the shank.
inline capture::SegmentGroups plug_in_gait_segment_groups() {
    return join({{"LFHD", "RFHD", "LBHD", "RBHD"},
                 {"C7", "T10", "CLAV", "STRN", "RBAK"},
                 {"LASI", "RASI", "LPSI", "RPSI"}},
                sided({{"SHO", "UPA", "ELB"},
                       {"ELB", "FRM", "WRA", "WRB"},
                       {"WRA", "WRB", "FIN"},
                       {"THI", "KNE"},
                       {"KNE", "TIB", "ANK"},
                       {"ANK", "HEE", "TOE"}}));
}

}  // namespace mimic::test
