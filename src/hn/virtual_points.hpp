// Virtual points (profile key "virtual", docs/hn-model.md "Virtual points"): a marker that the
// capture does not have, computed on every frame as a fixed offset in the frame of three markers
// it does have, so that a set without head markers (OpenCap's video markers) can still name a head.
// The point is an assumption, not a measurement: it moves rigidly with its three sources.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "formats/marker_take.hpp"
#include "src/hn/marker_set.hpp"

namespace mimic::hn {

// The frame of three points p0, p1, p2 (columns x, y, z, right-handed, orthonormal):
//   origin p0;  x = unit(p1 - p0);  z = unit((p1 - p0) x (p2 - p0));  y = z x x.
// So p1 lies on +x and p2 in the x-y plane on the +y side. False when the frame is degenerate:
// p1 or p2 closer than kVirtualMinArm to p0, or the sine of the angle at p0 below kVirtualMinSine
// (the three points nearly on a line, where the z axis turns freely).
inline constexpr double kVirtualMinArm = 1e-3;   // m
inline constexpr double kVirtualMinSine = 1e-3;  // about 0.06 deg
bool virtual_frame(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, Eigen::Matrix3d& axes);

// p0 + axes * offset; false (out untouched) when the frame is degenerate.
bool virtual_point(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                   const Eigen::Vector3d& offset, Eigen::Vector3d& out);

// The offset that puts the virtual point at `target` in the frame of p0, p1, p2 (the inverse of
// virtual_point, for a profile writer that knows where the point is on one frame); false when the
// frame is degenerate.
bool virtual_offset(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                    const Eigen::Vector3d& target, Eigen::Vector3d& offset);

// The take with the profile's virtual points appended as labelled markers, in the profile's order
// (after the take's own markers: the indices resolve_marker_set gives them). A sample is missing
// where a source is missing or the frame is degenerate, and filled where a source is filled.
// Throws FormatError naming the profile and the key ("virtual[0].name") for a name that is a label
// of the take, a source that is neither a label nor an earlier virtual point, or a frame that is
// degenerate on every frame where its sources are measured. No virtual points: the take unchanged.
MarkerTake with_virtual_points(MarkerTake take, const MarkerSetProfile& profile);

// What the notes say of each virtual point: its definition, the profile's own words on it, and the
// landmarks of `resolved` that use it ("virtual point vHEAD (assumed, not measured): ...").
std::vector<std::string> virtual_point_notes(const ResolvedMarkerSet& resolved, const std::vector<std::string>& labels);

}  // namespace mimic::hn
