#include "skeleton_hn.hpp"

#include "formats/format_error.hpp"
#include "src/hn/marker_placement.hpp"
#include "src/hn/synthetic_markers.hpp"
#include "src/core/embedded_samples.hpp"

namespace mimic::hn {

namespace {

constexpr const char* kJointPoints = "skeletons/joint_points.json";

std::string_view joint_points_text() {
    std::string_view text;
    if (!embedded_sample(kJointPoints, text)) throw FormatError(kJointPoints, "built-in file missing from this build");
    return text;
}

const MarkerPlacement& joint_placement() {
    static const MarkerPlacement placement = parse_marker_placement(joint_points_text(), kJointPoints);
    return placement;
}

}  // namespace

const MarkerSetProfile& skeleton_joint_profile() {
    static const MarkerSetProfile profile = [] {
        MarkerSetProfile p = parse_marker_set(joint_points_text(), kJointPoints);
        p.source = std::string("built-in ") + kJointPoints;
        return p;
    }();
    return profile;
}

MarkerTake skeleton_joint_points(const SkeletonTake& take, const SkeletonMap& map) {
    MarkerTake points = synthesize_markers(take, map, joint_placement());
    points.provenance.format = take.provenance.format.empty() ? "skeleton" : take.provenance.format;
    return points;
}

HumanTake skeleton_human_take(SkeletonTake take, const SkeletonHnOptions& options) {
    std::vector<std::string> notes;
    if (options.drop_tpose && drop_tpose_frame(take)) notes.push_back("skeleton: dropped the leading T-pose frame");
    const SkeletonMap map = map_skeleton(take, options.skeleton_map);
    for (const auto& n : map.notes) notes.push_back(n);

    HumanOptions human;
    human.profile = skeleton_joint_profile();
    human.cleaning.fill_gaps = false;  // joint centres are exact and complete
    human.cleaning.low_pass = false;
    human.calibration = options.calibration;
    human.hn = options.hn;
    HumanTake h = build_human_take(skeleton_joint_points(take, map), human);
    h.notes.insert(h.notes.begin(), notes.begin(), notes.end());
    return h;
}

}  // namespace mimic::hn
