// Marker placement: where each marker of a marker set sits on the body, as data in the marker-set
// profile ("placement" in samples/markersets/*.json), so that virtual markers can be put on a
// skeleton take (mimic synth-markers) and the HN model of a skeleton can use the same code as
// markers (samples/skeletons/joint_points.json).
//
// A marker is described in the rest pose of the skeleton, in its body axes (forward, left, up;
// see SkeletonMap::rest_axes), relative to a point of the skeleton:
//   "LSHO": {"on": "left_shoulder", "parent_frame": true, "offset": [0, 0, 0.04]}
//   "LWRA": {"on": "left_elbow", "at": "left_wrist", "offset": [0.03, 0, 0]}
//   "LTHI": {"on": "left_hip", "at": ["left_hip", "left_knee", 0.5], "offset": [0, 0.06, 0]}
// on:     the joint (a skeleton role) whose frame carries the marker: the marker is rigid in it.
//         parent_frame: carried by that joint's parent instead (the acromion moves with the
//         clavicle, not with the humerus).
// at:     the point of the rest pose the offset starts from: a role, "head_top" / "left_toe_tip" /
//         "right_toe_tip" (end sites), or [a, b, t] = (1 - t) a + t b. Default: the `on` joint.
// offset: metres along forward, left, up of the rest pose.
// level:  the `at` point is first moved to the height of the `on` joint in the rest pose (a point
//         ahead of the ankle along the foot, at the ankle's height: a horizontal foot axis).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "src/hn/skeleton_map.hpp"

namespace mimic::hn {

struct PlacedMarker {
    std::string name;
    SkeletonRole on = SkeletonRole::pelvis;
    bool parent_frame = false;
    std::string at_a, at_b;        // named points; at_b empty unless interpolated
    double at_t = 0.0;
    bool level = false;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // forward, left, up (m)
};

struct MarkerPlacement {
    std::string marker_set;        // profile name
    std::string source;
    std::vector<PlacedMarker> markers;
};

// The "placement" object of a profile's JSON text; FormatError(source, ...) when it is missing or
// wrong.
MarkerPlacement parse_marker_placement(std::string_view profile_json, const std::string& source);
// The placement of a built-in marker set by name, or of a profile file.
MarkerPlacement find_marker_placement(const std::string& name_or_path);

// A placement bound to one skeleton: per marker the carrying joint and the constant offset in its
// frame, c + R_c(t) * local (R_c the carrier's world orientation at frame t).
struct BoundMarker {
    int carrier = -1;
    Eigen::Vector3d local = Eigen::Vector3d::Zero();
};
std::vector<BoundMarker> bind_placement(const MarkerPlacement& placement, const SkeletonTake& take,
                                        const SkeletonMap& map);

}  // namespace mimic::hn
