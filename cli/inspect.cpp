// mimic inspect FILE [--json] [--markerset NAME|FILE] [--subject NAME]: what a capture file holds: format,
// processor, rate, frames, duration, units; every marker with its missing fraction, longest gap,
// the samples the file itself says were filled (C3D residual 0) and its mean residual; computed
// points apart; how
// far each marker strays from its segment's rigid body (the segments of the marker set matched
// from the labels, or of --markerset: a loose or sliding marker, a poor mate for the rigid fill);
// for a skeleton take, its joint tree. The physically impossible samples (non-finite, outside the
// take's capture volume, faster than a body moves; src/capture/sample_check.hpp) are counted per
// marker and listed by frame: cleaning treats them as missing. The subjects of a take of several
// performers are listed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "formats/capture_file.hpp"
#include "formats/format_error.hpp"
#include "formats/skeleton_reader.hpp"
#include "src/capture/sample_check.hpp"
#include "src/capture/segment_rigidity.hpp"
#include "src/hn/hn_take.hpp"
#include "src/hn/marker_set.hpp"
#include "src/hn/take_subjects.hpp"

namespace mimic::cli {

namespace {

nlohmann::json provenance_json(const Provenance& p) {
    nlohmann::json j;
    j["file"] = p.file;
    j["format"] = p.format;
    if (!p.processor.empty()) j["processor"] = p.processor;
    if (!p.storage.empty()) j["storage"] = p.storage;
    j["units"] = p.source_units;
    j["to_metres"] = p.to_metres;
    j["warnings"] = p.warnings;
    j["metadata"] = p.metadata;
    return j;
}

// Samples of a marker that are there but not measured (a C3D residual of 0: the writing software
// interpolated or filtered them).
std::size_t filled_frames(const MarkerTake& take, std::size_t m) {
    std::size_t n = 0;
    for (std::size_t f = 0; f < take.frame_count(); ++f) n += take.visible(f, m) && take.filled(f, m);
    return n;
}

// Mean of the residuals the file gave a marker's measured samples (C3D, MarkerTake::residuals),
// in metres; NaN when it gave none.
double mean_residual(const MarkerTake& take, std::size_t m) {
    if (!take.has_residuals()) return std::numeric_limits<double>::quiet_NaN();
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t f = 0; f < take.frame_count(); ++f) {
        const double r = take.residuals[f * take.marker_count() + m];
        if (std::isfinite(r)) sum += r, ++n;
    }
    return n ? sum / double(n) : std::numeric_limits<double>::quiet_NaN();
}

// The take's segments, from --markerset or the marker set `mimic hn` would choose
// (choose_marker_set), and how rigid each is (capture/segment_rigidity.hpp).
struct SegmentReport {
    std::string marker_set;  // empty: none
    std::string note;        // why there is no report, or how the marker set was chosen
    std::vector<std::string> names;  // per profile segment
    std::vector<capture::SegmentRigidity> rigidity;
    std::vector<hn::VirtualPointDef> virtual_points;  // the marker set's points computed from others
};

SegmentReport segment_report(const MarkerTake& take, const std::string& marker_set) {
    SegmentReport r;
    hn::MarkerSetProfile profile;
    if (!marker_set.empty()) {
        profile = hn::find_marker_set(marker_set);
        r.note = "as asked";
    } else if (hn::take_subjects(take).size() > 1) {
        r.note = "the labels are of several subjects: --subject NAME checks one subject's segments";
        return r;
    } else {
        // The set `hn` would use, by the same rule.
        try {
            hn::MarkerSetChoice choice = hn::choose_marker_set(take);
            profile = std::move(choice.profile);
            r.note = choice.guessed ? "guessed from the labels, as mimic markerset guess does" : "chosen from the labels";
        } catch (const FormatError&) {
            r.note = "no built-in marker set fits the labels and no guess from them builds the HN model; "
                     "'mimic markerset guess' shows what it lacks";
            return r;
        }
    }
    r.marker_set = profile.name;
    r.virtual_points = profile.virtual_points;
    if (profile.segments.empty()) {
        r.note = "marker set " + profile.name + " defines no segments";
        return r;
    }
    capture::SegmentGroups groups;
    for (const auto& s : profile.segments) {
        groups.push_back(s.markers);
        r.names.push_back(s.name);
    }
    const capture::ResolvedSegmentGroups resolved = capture::resolve_segment_groups(take, groups);
    r.rigidity = capture::segment_rigidity(take, resolved, 3);
    // segment_rigidity numbers the groups as resolved; the names are the profile's, which may
    // hold groups the take has fewer than two markers of.
    for (auto& segment : r.rigidity) segment.group = resolved.source[segment.group];
    if (r.rigidity.empty()) r.note = "no segment of " + profile.name + " has three markers measured together";
    return r;
}

nlohmann::json segments_json(const MarkerTake& take, const SegmentReport& r) {
    nlohmann::json j;
    j["marker_set"] = r.marker_set.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.marker_set);
    j["note"] = r.note;
    nlohmann::json groups = nlohmann::json::array();
    for (const auto& segment : r.rigidity) {
        nlohmann::json markers = nlohmann::json::array();
        for (const auto& m : segment.markers)
            markers.push_back({{"name", take.names()[m.marker]},
                               {"off_rigid_m", m.rms_m},
                               {"frame_to_frame_m", m.frame_to_frame_m}});
        groups.push_back({{"name", r.names[segment.group]}, {"frames", segment.frames}, {"markers", markers}});
    }
    j["groups"] = groups;
    nlohmann::json points = nlohmann::json::array();
    for (const hn::VirtualPointDef& v : r.virtual_points)
        points.push_back({{"name", v.name}, {"from", v.from}, {"offset_m", v.offset}, {"notes", v.notes}});
    j["virtual_points"] = points;
    return j;
}

// The marker set's virtual points: assumed positions, not measured ones (docs/hn-model.md).
void print_virtual_points(const SegmentReport& r, std::ostream& out) {
    for (const hn::VirtualPointDef& v : r.virtual_points) {
        char offset[96];
        std::snprintf(offset, sizeof offset, "(%.3f, %.3f, %.3f) m", v.offset[0], v.offset[1], v.offset[2]);
        out << "virtual    " << v.name << " (assumed, not measured): " << offset << " from " << v.from[0]
            << " in the frame of " << v.from[0] << ", " << v.from[1] << ", " << v.from[2]
            << (v.notes.empty() ? "" : "; " + v.notes) << "\n";
    }
}

void print_segments(const MarkerTake& take, const SegmentReport& r, std::ostream& out) {
    print_virtual_points(r, out);
    if (r.rigidity.empty()) {
        out << "segments   " << r.note << "\n";
        return;
    }
    out << "segments   marker set " << r.marker_set << " (" << r.note
        << "): each marker's distance from its segment's rigid body, RMS in mm (in brackets: the part that "
           "changes every frame)\n";
    std::size_t width = 0;
    for (const auto& segment : r.rigidity) width = std::max(width, r.names[segment.group].size());
    out << std::fixed << std::setprecision(2);
    for (const auto& segment : r.rigidity) {
        out << "  " << std::left << std::setw(int(width) + 2) << r.names[segment.group] << std::right
            << std::setw(7) << segment.frames << " frames ";
        for (const auto& m : segment.markers)
            out << "  " << take.names()[m.marker] << " " << m.rms_m * 1e3 << " (" << m.frame_to_frame_m * 1e3 << ")";
        out << "\n";
    }
    out.unsetf(std::ios::floatfield);
    out << std::setprecision(6);
}

// At most this many impossible samples are listed (JSON) or named (text); the counts are complete.
constexpr std::size_t kListedImpossible = 100, kNamedImpossible = 10;

nlohmann::json marker_take_json(const MarkerTake& take, const SegmentReport& segments, const capture::SampleCheck& check) {
    nlohmann::json j = provenance_json(take.provenance);
    j["rate_hz"] = take.rate_hz();
    j["frames"] = take.frame_count();
    j["first_frame"] = take.first_frame;
    j["duration_s"] = take.duration_s();
    if (!take.subject.empty()) j["subject"] = take.subject;
    j["subjects"] = hn::take_subjects(take);
    nlohmann::json markers = nlohmann::json::array();
    for (std::size_t m = 0; m < take.marker_count(); ++m) {
        const MarkerGapStats s = gap_stats(take, m);
        const double residual = mean_residual(take, m);
        markers.push_back({{"name", take.names()[m]},
                           {"missing_fraction", s.missing_fraction},
                           {"missing_frames", s.missing_frames},
                           {"filled_frames", filled_frames(take, m)},
                           {"impossible_samples", check.per_marker[m]},
                           {"mean_residual_m", std::isfinite(residual) ? nlohmann::json(residual) : nlohmann::json(nullptr)},
                           {"longest_gap_frames", s.longest_gap_frames},
                           {"longest_gap_s", take.rate_hz() > 0 ? double(s.longest_gap_frames) / take.rate_hz() : 0.0}});
    }
    j["markers"] = markers;
    nlohmann::json impossible = nlohmann::json::array();
    for (std::size_t i = 0; i < check.samples.size() && i < kListedImpossible; ++i) {
        const capture::ImpossibleSample& s = check.samples[i];
        impossible.push_back({{"marker", take.names()[s.marker]},
                              {"frame", take.first_frame + s.frame},
                              {"kind", capture::impossible_kind_name(s.kind)},
                              {"why", capture::describe_impossible(take, s)}});
    }
    j["impossible_samples"] = {{"count", check.samples.size()}, {"listed", impossible}};
    nlohmann::json computed = nlohmann::json::array();
    for (std::size_t i = 0; i < take.computed.names.size(); ++i)
        computed.push_back({{"name", take.computed.names[i]}, {"kind", take.computed.kinds[i]}});
    j["computed_points"] = computed;
    j["analog"] = {{"channels", take.analog.names.size()}, {"rate_hz", take.analog.rate_hz},
                   {"names", take.analog.names}};
    nlohmann::json events = nlohmann::json::array();
    for (const auto& e : take.events) events.push_back({{"label", e.label}, {"context", e.context}, {"time_s", e.time_s}});
    j["events"] = events;
    j["segments"] = segments_json(take, segments);
    return j;
}

std::string percent(double fraction) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(1) << 100.0 * fraction << "%";
    return s.str();
}

void print_marker_take(const MarkerTake& take, const SegmentReport& segments, const capture::SampleCheck& check,
                       std::ostream& out) {
    const Provenance& p = take.provenance;
    out << "file       " << p.file << "\n";
    out << "format     " << p.format;
    if (!p.processor.empty()) out << " (" << p.processor << " processor, " << p.storage << " storage)";
    out << "\n";
    out << "rate       " << take.rate_hz() << " Hz\n";
    out << "frames     " << take.frame_count() << " (first frame " << take.first_frame << ")\n";
    out << "duration   " << std::fixed << std::setprecision(3) << take.duration_s() << " s\n";
    out.unsetf(std::ios::floatfield);
    out << "units      " << p.source_units << " (x" << p.to_metres << " to metres)\n";
    if (!take.subject.empty()) out << "subject    " << take.subject << "\n";
    if (const auto subjects = hn::take_subjects(take); subjects.size() > 1) {
        out << "subjects   " << subjects.size() << ":";
        for (const auto& s : subjects) out << " " << s;
        out << " (labels prefixed NAME:; pick one with --subject NAME)\n";
    }
    out << "markers    " << take.marker_count() << "\n";
    const bool residuals = take.has_residuals();
    out << "  " << std::left << std::setw(24) << "name" << std::setw(10) << "missing" << std::setw(14) << "longest gap"
        << std::setw(12) << "impossible" << (residuals ? "filled in file  mean residual\n" : "filled in file\n");
    for (std::size_t m = 0; m < take.marker_count(); ++m) {
        const MarkerGapStats s = gap_stats(take, m);
        const double frames = double(std::max<std::size_t>(take.frame_count(), 1));
        out << "  " << std::setw(24) << take.names()[m] << std::setw(10) << percent(s.missing_fraction)
            << std::setw(14) << (std::to_string(s.longest_gap_frames) + " frames") << std::setw(12)
            << check.per_marker[m];
        if (!residuals) {
            out << percent(double(filled_frames(take, m)) / frames) << "\n";
            continue;
        }
        out << std::setw(16) << percent(double(filled_frames(take, m)) / frames);
        const double r = mean_residual(take, m);
        if (std::isfinite(r)) out << std::fixed << std::setprecision(2) << r * 1e3 << " mm" << std::defaultfloat;
        else out << "-";
        out << "\n";
    }
    out << std::right;
    if (!take.computed.names.empty()) {
        std::map<std::string, std::size_t> by_kind;
        for (const auto& k : take.computed.kinds) ++by_kind[k];
        out << "computed   " << take.computed.names.size() << " points, not markers:";
        for (const auto& [kind, n] : by_kind) out << " " << kind << " " << n;
        out << "\n";
    }
    if (!take.analog.names.empty())
        out << "analog     " << take.analog.names.size() << " channels at " << take.analog.rate_hz << " Hz\n";
    if (!take.events.empty()) out << "events     " << take.events.size() << "\n";
    print_segments(take, segments, out);
    if (!check.samples.empty()) {
        out << "impossible " << check.samples.size() << " samples no body can make, treated as missing by cleaning:\n";
        for (std::size_t i = 0; i < check.samples.size() && i < kNamedImpossible; ++i)
            out << "  " << capture::describe_impossible(take, check.samples[i]) << "\n";
        if (check.samples.size() > kNamedImpossible)
            out << "  and " << check.samples.size() - kNamedImpossible << " more (--json lists " << kListedImpossible << ")\n";
    }
    for (const auto& w : p.warnings) out << "warning    " << w << "\n";
}

nlohmann::json skeleton_take_json(const SkeletonTake& take) {
    nlohmann::json j = provenance_json(take.provenance);
    j["rate_hz"] = take.rate_hz();
    j["frames"] = take.frame_count();
    j["duration_s"] = take.duration_s();
    j["tpose_first_frame"] = take.tpose_first_frame;
    nlohmann::json joints = nlohmann::json::array();
    for (std::size_t i = 0; i < take.joint_count(); ++i) {
        const SkeletonJoint& joint = take.joint(i);
        joints.push_back({{"name", joint.name},
                          {"parent", joint.parent < 0 ? nlohmann::json(nullptr)
                                                      : nlohmann::json(take.joint(std::size_t(joint.parent)).name)},
                          {"end_site", joint.end_site},
                          {"channels", joint.channels}});
    }
    j["joints"] = joints;
    return j;
}

void print_skeleton_take(const SkeletonTake& take, std::ostream& out) {
    const Provenance& p = take.provenance;
    out << "file       " << p.file << "\n";
    out << "format     " << p.format << " (skeleton take)\n";
    out << "rate       " << take.rate_hz() << " Hz\n";
    out << "frames     " << take.frame_count() << (take.tpose_first_frame ? " (first frame is a T-pose)" : "") << "\n";
    out << "duration   " << std::fixed << std::setprecision(3) << take.duration_s() << " s\n";
    out.unsetf(std::ios::floatfield);
    out << "units      " << p.source_units << " (x" << p.to_metres << " to metres)\n";
    out << "joints     " << take.joint_count() << "\n";
    for (const auto& line : joint_tree_lines(take)) out << "  " << line << "\n";
    for (const auto& w : p.warnings) out << "warning    " << w << "\n";
}

}  // namespace

void add_inspect_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("inspect", "Describe a capture file (C3D, TRC, BVH, FBX)");
    auto file = std::make_shared<std::string>();
    auto json = std::make_shared<bool>(false);
    cmd->add_option("FILE", *file, "capture file: C3D, TRC, or a skeleton take (BVH, FBX)")->required();
    auto marker_set = std::make_shared<std::string>();
    auto subject = std::make_shared<std::string>();
    cmd->add_option("--subject", *subject, "inspect this subject's markers only: " + kSubjectHelp);
    cmd->add_flag("--json", *json, "print one JSON object instead of text");
    cmd->add_option("--markerset", *marker_set,
                    "marker set whose segments are checked for rigidity: " + kMarkerSetHelp +
                    "; default: the one the labels match");
    cmd->footer("Example: mimic inspect take.c3d --json > take.json");
    cmd->callback([file, json, marker_set, subject] {
        // Build the whole answer before printing anything, so an error leaves no partial output.
        std::ostringstream out;
        if (detect_capture_kind(*file) == CaptureKind::skeleton) {
            const SkeletonTake take = read_skeleton(*file);
            if (*json) out << skeleton_take_json(take).dump(2) << "\n";
            else print_skeleton_take(take, out);
        } else {
            MarkerTake take = read_marker_file(*file);
            if (!subject->empty()) take = hn::select_subject(std::move(take), *subject);
            const capture::SampleCheck check = capture::check_samples(take);
            // Rigidity as cleaning will see the take: without the impossible samples.
            MarkerTake possible = take;
            capture::reject_samples(possible, check);
            const SegmentReport segments = segment_report(possible, *marker_set);
            if (*json) out << marker_take_json(take, segments, check).dump(2) << "\n";
            else print_marker_take(take, segments, check, out);
        }
        std::cout << out.str();
    });
}

}  // namespace mimic::cli
