// Which C3D points are markers, and what they are called. A C3D POINT section mixes measured
// markers with values computed by the capture software; mimic keeps only the markers in
// MarkerTake's marker list and moves the rest to MarkerTake::computed, with a kind:
//   "angle", "force", "moment", "power", "scalar", "modeled": named in POINT:ANGLES, FORCES,
//       MOMENTS, POWERS, SCALARS, MODELED_MARKERS (C3D User Guide, POINT group), or in a vendor
//       group that POINT:TYPE_GROUPS declares (kind = its singular name, lower case);
//   "unlabelled": labels starting with '*' (Vicon's unidentified trajectories, "*115"): real
//       measurements, but with no identity no marker set can use them;
//   "segment": Plug-in Gait segment axes, four consecutive labels XXXO XXXA XXXL XXXP (origin,
//       anterior, lateral, proximal points of segment XXX, e.g. PELO PELA PELL PELP), which
//       Vicon Nexus writes as points without listing them in any group.
// Labels lose a subject prefix ("TakeoMonday:LFHD" -> "LFHD") when every point carries the same
// one (or SUBJECTS:LABEL_PREFIXES names it). A label that is empty or generic ("M012", "Marker3",
// "12") is replaced by its POINT:DESCRIPTIONS entry when that looks like a label (one word,
// unique): Cortex exports keep the real name there.
#pragma once

#include <string>
#include <vector>

#include "c3d_parameters.hpp"

namespace mimic::c3d {

struct PointRoles {
    std::vector<std::string> names;         // per point, final label
    std::vector<std::string> kinds;         // per point: "" for a marker, else the computed kind
    std::vector<std::string> descriptions;  // per point, may be ""
    std::string subject;                    // "TakeoMonday" ("" when none)
    std::string subject_prefix;             // "TakeoMonday:" as stripped
    bool labels_from_descriptions = false;
};

// Roles of `point_count` points. Throws nothing; problems go to `warnings`. Returns names empty
// when the file has no usable labels at all (the caller reports it).
PointRoles classify_points(const Parameters& parameters, std::size_t point_count, std::vector<std::string>& warnings);

// Kinds whose values are positions (converted to metres like markers).
bool is_position_kind(const std::string& kind);

}  // namespace mimic::c3d
