#include "hn_take.hpp"

#include <cstdio>
#include <sstream>

#include "formats/format_error.hpp"
#include "src/hn/markerset_guess.hpp"
#include "src/hn/take_subjects.hpp"
#include "src/hn/virtual_points.hpp"

namespace mimic::hn {

namespace {

std::string percent(double f) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f%%", 100.0 * f);
    return buf;
}

// Per label: some sample is measured (visible, not a fill of the file's writer) and possible.
MeasuredLabels measured_labels(const MarkerTake& take, const capture::SampleCheck& check) {
    std::vector<std::size_t> measured(take.marker_count(), 0);
    for (std::size_t f = 0; f < take.frame_count(); ++f)
        for (std::size_t m = 0; m < take.marker_count(); ++m) measured[m] += take.visible(f, m) && !take.filled(f, m);
    for (const auto& s : check.samples)
        if (take.visible(s.frame, s.marker) && !take.filled(s.frame, s.marker)) --measured[s.marker];
    MeasuredLabels out(take.marker_count());
    for (std::size_t m = 0; m < take.marker_count(); ++m) out[m] = measured[m] > 0;
    return out;
}

std::string unmeasured_note(const MarkerSetMatch& match) {
    std::string s;
    for (const auto& m : match.unmeasured) s += " " + m;
    return s.empty() ? s : "; labelled but never measured, so not used:" + s;
}

}  // namespace

std::string no_fitting_marker_set_message(const MarkerTake& take, const MarkerSetGuess& guess,
                                          const MeasuredLabels& measured) {
    const auto ranked = rank_marker_sets(take.names(), builtin_marker_sets(), measured);
    std::string msg = "no built-in marker set builds the HN model from the labels (share of each set's markers: ";
    for (std::size_t i = 0; i < ranked.size(); ++i)
        msg += (i ? ", " : "") + ranked[i].profile->name + " " + percent(ranked[i].score());
    msg += ")";
    if (!guess.gaps.empty()) {
        msg += "; guessed from the labels, " + guess.gaps.describe();
    } else {
        std::string failed;
        for (const auto& c : guess.checks)
            if (c.compare(0, 8, "FAILED: ") == 0) failed += (failed.empty() ? "" : "; ") + c.substr(8);
        msg += "; a guess from the labels fails its standing-frame check (" + failed + ")";
    }
    return msg + ". " + kMarkerSetAdvice;
}

MarkerSetChoice choose_marker_set(const MarkerTake& take, const MeasuredLabels& measured) {
    MarkerSetChoice c;
    const auto best = best_fitting_marker_set(take.names(), builtin_marker_sets(), measured);
    if (best && marker_set_gaps(*best->profile, take.names(), measured).empty()) {
        c.profile = *best->profile;
        c.match = best->score();
        std::string note = "marker set " + c.profile.name + " chosen from the labels: " + std::to_string(best->found) +
                           " of " + std::to_string(best->total) + " markers";
        if (!best->missing.empty()) {
            note += " (missing:";
            for (const auto& m : best->missing) note += " " + m;
            note += unmeasured_note(*best) + ")";
        }
        c.notes.push_back(note);
        return c;
    }
    // No built-in set builds the model from these labels: a guess from them does when it passes
    // its standing-frame checks; otherwise the refusal says what is missing.
    const std::string& file = take.provenance.file;
    MarkerSetGuess guess = guess_marker_set(take);
    if (!guess.gaps.empty() || !guess.checks_passed) throw FormatError(file, no_fitting_marker_set_message(take, guess, measured));
    c.profile = std::move(guess.profile);
    c.match = 1.0;
    c.guessed = true;
    c.notes.push_back("marker set guessed from the labels (no built-in set fits them): " + std::to_string(guess.placed.size()) +
                      " of " + std::to_string(take.marker_count()) + " labels placed; 'mimic markerset guess " + file +
                      " -o lab.json' writes it to check");
    for (const auto& n : guess.corrections) c.notes.push_back("marker set guess: " + n);
    for (const auto& n : guess.assumptions) c.notes.push_back("marker set guess: " + n);
    return c;
}

HumanTake build_human_take(MarkerTake take, const HumanOptions& options) {
    const std::string file = take.provenance.file;
    take = select_subject(std::move(take), options.subject);
    HumanTake h;
    // The impossible samples, found before the marker set is bound (a label whose every sample is
    // impossible is never measured) and before calibration sees them. With the check off, the
    // detection still runs: such a sample would reach the calibration and the HN model as if
    // measured, so the take is refused, naming it.
    capture::SampleCheckOptions detection = options.cleaning.samples;
    detection.enabled = true;
    const capture::SampleCheck check = capture::check_samples(take, detection);
    if (!options.cleaning.samples.enabled && !check.samples.empty())
        throw FormatError(file, capture::describe_impossible(take, check.samples.front()) + " (" +
                                    std::to_string(check.samples.size()) +
                                    " impossible samples in all); the sample check is off (--no-sample-check): "
                                    "turn it on to treat them as missing and fill them");
    const MeasuredLabels measured = measured_labels(take, check);
    if (!options.subject.empty()) h.notes.push_back("subject " + options.subject);
    MarkerSetProfile profile;
    if (options.profile || !options.marker_set.empty()) {
        profile = options.profile ? *options.profile : find_marker_set(options.marker_set);
        const auto ranked = rank_marker_sets(take.names(), {profile}, measured);
        h.marker_set_match = ranked.front().score();
        h.notes.push_back("marker set " + profile.name + " (as asked): " + percent(h.marker_set_match) +
                          " of its markers present and measured" + unmeasured_note(ranked.front()));
    } else {
        MarkerSetChoice choice = choose_marker_set(take, measured);
        profile = std::move(choice.profile);
        h.marker_set_match = choice.match;
        for (auto& n : choice.notes) h.notes.push_back(std::move(n));
    }
    h.marker_set = resolve_marker_set(profile, take.names(), file, measured);
    for (const auto& n : h.marker_set.notes) h.notes.push_back(n);

    capture::SegmentGroups groups;
    for (const auto& seg : profile.segments) groups.push_back(seg.markers);
    // The check above, unless it ran only to refuse (the check off): then cleaning's own, empty one.
    const capture::SampleCheck* checked = options.cleaning.samples.enabled ? &check : nullptr;
    for (auto& n : capture::clean_take(take, groups, options.cleaning, checked).notes) h.notes.push_back(std::move(n));
    // The virtual points from the cleaned (gap-filled) sources, after the take's own markers: the
    // indices resolve_marker_set bound them to.
    take = with_virtual_points(std::move(take), profile);

    h.calibration = calibrate_floor(take, h.marker_set, options.calibration);
    {
        std::ostringstream s;
        s << "calibration: up axis " << h.calibration.up_axis << ", standing frames " << h.calibration.stand_begin << "-"
          << h.calibration.stand_end << ", performer " << h.calibration.performer_height_m << " m, scale "
          << h.calibration.scale;
        h.notes.push_back(s.str());
    }
    for (const auto& n : h.calibration.notes) h.notes.push_back(n);
    apply_calibration(h.calibration, take);
    h.markers = std::move(take);
    h.hn = compute_hn(h.markers, h.marker_set, options.hn, h.calibration.stand_begin, h.calibration.stand_end, &h.notes);
    return h;
}

}  // namespace mimic::hn
