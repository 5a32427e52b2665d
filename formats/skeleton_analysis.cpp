#include "skeleton_analysis.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace mimic {
namespace {

constexpr double kAdultHeightM = 1.7;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Lower-case name without separators and namespace prefix ("mixamorig:Left_Hand" -> "lefthand").
std::string plain_name(const std::string& name) {
    const std::size_t colon = name.rfind(':');
    std::string out;
    for (char c : name.substr(colon == std::string::npos ? 0 : colon + 1))
        if (std::isalnum(static_cast<unsigned char>(c))) out += char(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

int find_joint(const SkeletonTake& take, std::initializer_list<const char*> names) {
    for (std::size_t j = 0; j < take.joint_count(); ++j)
        for (const char* n : names)
            if (plain_name(take.joint(j).name) == n) return int(j);
    return -1;
}

double angle_deg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
    return a.angularDistance(b) * kRadToDeg;
}

// Largest change of any animated joint's local rotation between two frames.
double step_deg(const SkeletonTake& take, std::size_t f0, std::size_t f1) {
    double worst = 0.0;
    for (std::size_t j = 0; j < take.joint_count(); ++j)
        if (!take.joint(j).end_site) worst = std::max(worst, angle_deg(take.rotation(f0, j), take.rotation(f1, j)));
    return worst;
}

}  // namespace

UnitGuess guess_units_from_height(double h) {
    struct Candidate {
        double to_metres;
        const char* units;
        const char* label;
    };
    static const Candidate candidates[] = {{1.0, "m", "metres"},
                                           {kCmuBvhMetresPerUnit, "cmu", "the CMU BVH unit (0.05644 m)"},
                                           {0.01, "cm", "centimetres"},
                                           {0.001, "mm", "millimetres"}};
    const Candidate* best = &candidates[0];
    double best_error = INFINITY;
    for (const Candidate& c : candidates) {
        const double error = h > 0 ? std::abs(std::log(h * c.to_metres / kAdultHeightM)) : 0.0;
        if (error < best_error) best_error = error, best = &c;
    }
    char reason[200];
    std::snprintf(reason, sizeof reason,
                  "units guessed as %s from the rest-pose height %.4g units (%.3g m); pass to_metres to override",
                  best->label, h, h * best->to_metres);
    return {best->to_metres, best->units, reason};
}

double rest_height(const SkeletonTake& take) {
    const SkeletonPose rest = take.rest_pose();
    if (rest.positions.empty()) return 0.0;
    Eigen::Vector3d lo = rest.positions[0], hi = rest.positions[0];
    for (const auto& p : rest.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    return (hi - lo).maxCoeff();
}

TposeCheck detect_tpose_first_frame(const SkeletonTake& take) {
    TposeCheck check;
    const std::size_t frames = take.frame_count();
    if (frames < 3 || take.joint_count() == 0) return check;

    check.jump_deg = step_deg(take, 0, 1);
    std::vector<double> steps;
    for (std::size_t f = 1; f + 1 < frames && steps.size() < 240; ++f) steps.push_back(step_deg(take, f, f + 1));
    std::nth_element(steps.begin(), steps.begin() + std::ptrdiff_t(steps.size() / 2), steps.end());
    check.typical_step_deg = steps[steps.size() / 2];
    const bool jumps = check.jump_deg > 10.0 && check.jump_deg > 4.0 * std::max(check.typical_step_deg, 0.5);

    check.near_rest = true;
    for (std::size_t j = 1; j < take.joint_count(); ++j)
        if (!take.joint(j).end_site && angle_deg(take.rotation(0, j), take.joint(j).rest_rotation) > 20.0)
            check.near_rest = false;

    // Arms horizontal: the hand-to-hand line is within 15 deg of perpendicular to root -> head and
    // at least 60 % of the rest-pose height long (arm span is about the body height).
    const int left = find_joint(take, {"lefthand", "lhand", "handl", "leftwrist", "lwrist", "wristl"});
    const int right = find_joint(take, {"righthand", "rhand", "handr", "rightwrist", "rwrist", "wristr"});
    const int head = find_joint(take, {"head"});
    if (left >= 0 && right >= 0 && head >= 0) {
        const SkeletonPose pose = take.world_pose(0);
        const Eigen::Vector3d span = pose.positions[std::size_t(left)] - pose.positions[std::size_t(right)];
        const Eigen::Vector3d up = (pose.positions[std::size_t(head)] - pose.positions[0]).normalized();
        const double tilt = std::asin(std::min(1.0, std::abs(span.normalized().dot(up)))) * kRadToDeg;
        check.arms_horizontal = tilt < 15.0 && span.norm() > 0.6 * rest_height(take);
    }
    check.tpose = jumps && (check.arms_horizontal || check.near_rest);

    char reason[240];
    std::snprintf(reason, sizeof reason,
                  "first frame %s a T-pose: jump to frame 2 %.1f deg (typical step %.2f deg), arms %s, joints %s rest",
                  check.tpose ? "looks like" : "is not", check.jump_deg, check.typical_step_deg,
                  check.arms_horizontal ? "horizontal" : "not horizontal (or hands not found)",
                  check.near_rest ? "near" : "away from");
    check.reason = reason;
    return check;
}

}  // namespace mimic
