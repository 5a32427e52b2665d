// Marker-set profiles: data (samples/markersets/*.json) that define every HN element from marker
// names, with fallbacks for missing markers. A profile has
//   landmarks: name -> list of alternatives, each a list of markers whose centroid is the landmark
//              (the first alternative whose markers all exist in the take is used for the whole take,
//              so a landmark never jumps between definitions mid-take);
//   elements:  HN element -> rule on landmarks (defaults in samples/markersets/hn_elements.json);
//   segments:  optional rigid groups, segment name -> markers (gap filling);
//   placement: optional, where each marker sits on the body (src/hn/marker_placement.hpp);
//   virtual:   optional, markers computed from others (src/hn/virtual_points.hpp), usable as labels.
// The profile of a take is chosen from its labels (rank_marker_sets) unless the user names one.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "src/hn/hn_frame.hpp"

namespace mimic::hn {

struct LandmarkDef {
    std::string name;
    std::vector<std::vector<std::string>> alternatives;
};

enum class HnRuleKind { position, ground_position, direction, cross, arm_normal };

// How one HN element is computed from landmarks (names until resolved).
//   position / ground_position: a = landmark
//   direction:  unit(b - a); optionally orthogonal to unit(d - c) (orthogonal) and horizontal (ground)
//   cross:      unit((b - a) x (d - c))
//   arm_normal: a shoulder, b elbow, c wrist: thesis eq. 3.1, N = V0 x V1 with
//               V0 = unit(p0 - p1), V1 = unit(p0 - p2), kept continuous through a straight arm
struct HnRule {
    HnRuleKind kind = HnRuleKind::position;
    std::array<std::string, 4> landmarks;  // a, b, c, d as above
    bool orthogonal = false;
    bool ground = false;
    // Calibrated at the standing posture (the thesis's standard posture looks forward): the offset
    // between the marker-derived direction and the body's forward direction is measured there and
    // removed in every frame. Needs a lateral axis: orthogonal_to of a direction, the first pair of
    // a cross.
    bool neutral = false;
};

// Markers on one body segment that keep their mutual distances (rigid-segment gap filling,
// src/capture/rigid_segment_fill.hpp).
struct SegmentDef {
    std::string name;
    std::vector<std::string> markers;
};

// A virtual point (key "virtual"): a marker at a fixed offset in the frame of three sources (labels
// of the take or earlier virtual points), src/hn/virtual_points.hpp says how the frame is built.
struct VirtualPointDef {
    std::string name;
    std::array<std::string, 3> from;    // origin, x toward, x-y plane
    std::array<double, 3> offset{};     // m, in the frame's x y z
    std::string notes;                  // the profile's own words on it (the assumption), reported
};

struct MarkerSetProfile {
    std::string name;
    std::string title;
    std::string source;              // file path or "built-in"
    double head_top_offset_m = 0.0;  // top of the head above the highest head marker
    std::vector<LandmarkDef> landmarks;
    std::array<HnRule, kHnElementCount> rules;
    std::vector<SegmentDef> segments;  // optional "segments": name -> markers
    std::vector<VirtualPointDef> virtual_points;  // optional "virtual", in their order

    const LandmarkDef* find_landmark(std::string_view landmark) const;
};

// Parses a profile; `source` names it in messages ("lab.json: key 'landmarks.head_centre': ...").
MarkerSetProfile parse_marker_set(std::string_view json_text, const std::string& source);
MarkerSetProfile load_marker_set_file(const std::string& path);
// The profiles shipped in samples/markersets (compiled in).
const std::vector<MarkerSetProfile>& builtin_marker_sets();
// A built-in profile by name, or a profile file when `name_or_path` names a file.
MarkerSetProfile find_marker_set(const std::string& name_or_path);

struct MarkerSetMatch {
    const MarkerSetProfile* profile = nullptr;
    std::size_t found = 0;  // distinct markers of the profile's first alternatives present
    std::size_t total = 0;
    std::vector<std::string> missing;     // not among the labels, or labelled but never measured
    std::vector<std::string> unmeasured;  // of `missing`, those labelled but never measured
    double score() const { return total ? double(found) / double(total) : 0.0; }
};

// Per label of a take, whether it holds at least one measured sample (visible, not filled by the
// file's writer) that is not impossible (src/capture/sample_check.hpp): a label that is never
// measured counts as missing when a marker set is chosen and bound. Empty: every label measured.
using MeasuredLabels = std::vector<std::uint8_t>;

// The labels of a take followed by the profile's virtual point names (in their order: the indices
// with_virtual_points gives their trajectories), and which are measured: a virtual point is when
// each of its sources is a label (or an earlier virtual point) that is measured. No virtual
// points: the labels and `measured` as given. `strict`: a virtual name that is a label of the take,
// or a source that is neither a label nor an earlier virtual point, throws FormatError naming the
// profile file and the key; otherwise such a point counts as not measured.
struct LabelsWithVirtual {
    std::vector<std::string> labels;
    MeasuredLabels measured;
};
LabelsWithVirtual labels_with_virtual_points(const MarkerSetProfile& profile, const std::vector<std::string>& labels,
                                             const MeasuredLabels& measured, bool strict);

// All profiles ranked by how many of their markers the labels contain (and measure), best first.
std::vector<MarkerSetMatch> rank_marker_sets(const std::vector<std::string>& labels,
                                             const std::vector<MarkerSetProfile>& profiles,
                                             const MeasuredLabels& measured = {});

// The share of a profile's first-choice markers the labels must hold for the profile to be chosen
// without being asked for: below it the take is not of that set (a few shared names such as C7 or
// STRN do not make two sets alike).
inline constexpr double kMarkerSetMinMatch = 0.5;
// The best of `profiles` when it reaches kMarkerSetMinMatch (the rule `hn`, `retarget`, `batch` and
// `inspect` share), else nothing.
std::optional<MarkerSetMatch> best_fitting_marker_set(const std::vector<std::string>& labels,
                                                      const std::vector<MarkerSetProfile>& profiles,
                                                      const MeasuredLabels& measured = {});

// What keeps a profile from building the HN model on these labels: the elements, and each landmark
// they need that no alternative of it finds, once, with the markers its first choice lacks.
struct MarkerSetGaps {
    std::vector<HnElement> elements;
    std::vector<std::string> landmarks;  // "head_back (LBHD RBHD)"
    bool empty() const { return elements.empty(); }
    // "3 of 15 HN elements cannot be built (head_position, ...): landmarks not found: ..."
    std::string describe() const;
};
MarkerSetGaps marker_set_gaps(const MarkerSetProfile& profile, const std::vector<std::string>& labels,
                              const MeasuredLabels& measured = {});

// Where a refusal points a user whose labels no profile fits.
inline constexpr const char* kMarkerSetAdvice =
    "Write a profile from the labels with 'mimic markerset guess TAKE -o lab.json', check it, and pass "
    "--markerset lab.json (format: docs/hn-model.md, \"Marker-set profiles\")";

// A profile bound to the marker indices of one take.
struct ResolvedMarkerSet {
    MarkerSetProfile profile;
    std::vector<std::vector<int>> landmark_markers;  // per profile landmark; empty = unavailable
    struct Rule {
        HnRuleKind kind = HnRuleKind::position;
        std::array<int, 4> landmark{-1, -1, -1, -1};
        bool orthogonal = false;
        bool ground = false;
        bool neutral = false;
    };
    std::array<Rule, kHnElementCount> rules;
    std::vector<std::string> notes;  // fallbacks used, e.g. "head_back: using C7 (LBHD RBHD missing)"

    int landmark_index(std::string_view landmark) const;
};

// Binds the profile to the labels; an alternative holding a label that is never measured is passed
// over, and the notes say so. Throws FormatError(file, ...) naming the HN elements that cannot be
// built and each missing landmark once (marker_set_gaps; a never-measured marker is marked so),
// and where to go from there.
ResolvedMarkerSet resolve_marker_set(const MarkerSetProfile& profile, const std::vector<std::string>& labels,
                                     const std::string& file, const MeasuredLabels& measured = {});

}  // namespace mimic::hn
