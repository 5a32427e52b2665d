#include "virtual_points.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Geometry>

#include "formats/format_error.hpp"

namespace mimic::hn {

bool virtual_frame(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, Eigen::Matrix3d& axes) {
    const Eigen::Vector3d a = p1 - p0, b = p2 - p0;
    const double na = a.norm(), nb = b.norm();
    if (!std::isfinite(na) || !std::isfinite(nb) || na < kVirtualMinArm || nb < kVirtualMinArm) return false;
    const Eigen::Vector3d n = a.cross(b);
    // |a x b| = |a| |b| sin(angle at p0).
    if (!(n.norm() >= kVirtualMinSine * na * nb)) return false;
    const Eigen::Vector3d x = a / na, z = n.normalized();
    axes.col(0) = x;
    axes.col(1) = z.cross(x);
    axes.col(2) = z;
    return true;
}

bool virtual_point(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                   const Eigen::Vector3d& offset, Eigen::Vector3d& out) {
    Eigen::Matrix3d axes;
    if (!virtual_frame(p0, p1, p2, axes)) return false;
    out = p0 + axes * offset;
    return true;
}

bool virtual_offset(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                    const Eigen::Vector3d& target, Eigen::Vector3d& offset) {
    Eigen::Matrix3d axes;
    if (!virtual_frame(p0, p1, p2, axes)) return false;
    offset = axes.transpose() * (target - p0);  // the axes are orthonormal
    return true;
}

MarkerTake with_virtual_points(MarkerTake take, const MarkerSetProfile& profile) {
    if (profile.virtual_points.empty()) return take;
    const std::size_t n0 = take.marker_count(), frames = take.frame_count();
    // Checks the names and sources (the same rule resolve_marker_set binds with).
    const LabelsWithVirtual ext = labels_with_virtual_points(profile, take.names(), {}, true);
    const std::size_t n = ext.labels.size();

    MarkerTake out(ext.labels, take.rate_hz(), frames);
    out.provenance = take.provenance;
    out.descriptions = take.descriptions;
    if (!out.descriptions.empty()) out.descriptions.resize(n);
    out.subject = take.subject;
    out.first_frame = take.first_frame;
    out.computed = std::move(take.computed);
    out.analog = std::move(take.analog);
    out.events = std::move(take.events);
    out.non_finite = take.non_finite;  // the take's own markers keep their indices
    if (take.has_residuals()) {
        // No residual for a computed point: NaN, no camera (marker_take.hpp).
        out.residuals.assign(frames * n, std::numeric_limits<float>::quiet_NaN());
        out.camera_masks.assign(frames * n, 0);
    }
    for (std::size_t f = 0; f < frames; ++f)
        for (std::size_t m = 0; m < n0; ++m) {
            if (take.visible(f, m)) out.at(f, m) = take.at(f, m);
            out.mark_filled(f, m, take.filled(f, m));
            if (take.has_residuals()) {
                out.residuals[f * n + m] = take.residuals[f * n0 + m];
                out.camera_masks[f * n + m] = take.camera_masks[f * n0 + m];
            }
        }

    for (std::size_t k = 0; k < profile.virtual_points.size(); ++k) {
        const VirtualPointDef& v = profile.virtual_points[k];
        const std::size_t m = n0 + k;
        std::array<std::size_t, 3> src{};
        for (std::size_t i = 0; i < 3; ++i) src[i] = std::size_t(out.find(v.from[i]));  // found: checked above
        const Eigen::Vector3d offset(v.offset[0], v.offset[1], v.offset[2]);
        std::size_t measured = 0, degenerate = 0;
        for (std::size_t f = 0; f < frames; ++f) {
            if (!out.visible(f, src[0]) || !out.visible(f, src[1]) || !out.visible(f, src[2])) continue;
            ++measured;
            Eigen::Vector3d p;
            if (!virtual_point(out.at(f, src[0]), out.at(f, src[1]), out.at(f, src[2]), offset, p)) {
                ++degenerate;
                continue;
            }
            out.at(f, m) = p;
            out.mark_filled(f, m, out.filled(f, src[0]) || out.filled(f, src[1]) || out.filled(f, src[2]));
        }
        if (measured > 0 && degenerate == measured)
            throw FormatError(profile.source, "key 'virtual[" + std::to_string(k) + "].from': the frame of " + v.from[0] +
                                                  ", " + v.from[1] + ", " + v.from[2] + " is degenerate (two of them "
                                                  "together, or the three on a line) on all " + std::to_string(measured) +
                                                  " frames where they are measured, so '" + v.name + "' has no place");
    }
    return out;
}

std::vector<std::string> virtual_point_notes(const ResolvedMarkerSet& resolved, const std::vector<std::string>& labels) {
    std::vector<std::string> out;
    const MarkerSetProfile& p = resolved.profile;
    for (std::size_t k = 0; k < p.virtual_points.size(); ++k) {
        const VirtualPointDef& v = p.virtual_points[k];
        const int index = int(labels.size() + k);
        std::string users;
        int count = 0;
        for (std::size_t l = 0; l < resolved.landmark_markers.size(); ++l) {
            const auto& markers = resolved.landmark_markers[l];
            if (std::find(markers.begin(), markers.end(), index) != markers.end())
                users += (users.empty() ? "" : ", ") + p.landmarks[l].name, ++count;
        }
        char offset[96];
        std::snprintf(offset, sizeof offset, "(%.3f, %.3f, %.3f) m", v.offset[0], v.offset[1], v.offset[2]);
        out.push_back("virtual point " + v.name + " (assumed, not measured): offset " + offset + " from " + v.from[0] +
                      " in the frame of " + v.from[0] + ", " + v.from[1] + ", " + v.from[2] + "; " +
                      (count == 0   ? std::string("no landmark uses it")
                       : count == 1 ? "landmark " + users + " is virtual"
                                    : "landmarks " + users + " are virtual") +
                      (v.notes.empty() ? "" : ": " + v.notes));
    }
    return out;
}

}  // namespace mimic::hn
