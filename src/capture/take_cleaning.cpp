#include "take_cleaning.hpp"

#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "formats/format_error.hpp"

namespace mimic::capture {

namespace {

std::string number(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

// Refuses, before anything is changed, what the take cannot honour, naming the file.
void check_options(const MarkerTake& take, const CleaningOptions& options) {
    const std::string& file = take.provenance.file;
    if (options.fill_gaps && !(options.gap_fill.max_gap_s >= 0.0))
        throw FormatError(file, "cleaning: the longest gap to fill must be 0 s or more, got " +
                                    number(options.gap_fill.max_gap_s) + " s");
    if (!options.low_pass || take.frame_count() == 0) return;
    const ButterworthOptions& lp = options.low_pass_filter;
    const double nyquist = 0.5 * take.rate_hz();
    if (!(lp.cutoff_hz > 0.0) || !(lp.cutoff_hz < nyquist))
        throw FormatError(file, "low-pass cutoff " + number(lp.cutoff_hz) + " Hz must lie between 0 and the Nyquist frequency of this " +
                                    number(take.rate_hz()) + " Hz take (" + number(nyquist) +
                                    " Hz): choose a lower cutoff, or no low-pass");
    if (lp.order < 2 || lp.order > 16 || lp.order % 2 != 0)
        throw FormatError(file, "low-pass order must be even, 2 to 16 (per pass), got " + std::to_string(lp.order));
}

// Per marker, counts into `field` the samples not yet `seen` that `take` now has, and marks them seen.
void count_new(const MarkerTake& take, std::vector<std::uint8_t>& seen, std::size_t MarkerCleaning::*field,
               std::vector<MarkerCleaning>& markers) {
    for (std::size_t f = 0; f < take.frame_count(); ++f)
        for (std::size_t m = 0; m < take.marker_count(); ++m) {
            std::uint8_t& s = seen[f * take.marker_count() + m];
            if (!s && take.visible(f, m)) {
                s = 1;
                ++(markers[m].*field);
            }
        }
}

}  // namespace

CleaningReport clean_take(MarkerTake& take, const SegmentGroups& segments, const CleaningOptions& options,
                          const SampleCheck* checked) {
    check_options(take, options);
    CleaningReport report;
    report.markers.resize(take.marker_count());
    if (checked && checked->per_marker.size() != take.marker_count())
        throw std::invalid_argument("clean_take: the sample check given is of another take");
    report.samples = checked ? *checked : check_samples(take, options.samples);
    reject_samples(take, report.samples);
    for (std::size_t m = 0; m < take.marker_count(); ++m) report.markers[m].rejected = report.samples.per_marker[m];
    if (!report.samples.samples.empty()) report.notes.push_back("cleaning: " + impossible_summary(take, report.samples));
    std::vector<std::uint8_t> seen(take.frame_count() * take.marker_count(), 0);
    for (std::size_t f = 0; f < take.frame_count(); ++f)
        for (std::size_t m = 0; m < take.marker_count(); ++m) {
            seen[f * take.marker_count() + m] = take.visible(f, m);
            report.markers[m].missing_before += !take.visible(f, m);
        }
    if (options.fill_gaps) {
        // Rigid first: where three segment mates are measured it rebuilds the marker from the
        // segment's own motion (docs/capture-cleaning.md: 2.5 mm RMS over 1 s gaps on CMU 02_05,
        // where the smoother is off by 9 cm); the smoother then bridges what is left from both sides.
        // The mates are found in the data (any marker, by distance spread and rehearsal) unless
        // the options ask for the profile's groups: then a profile without segments has none.
        if (options.rigid_fill && (options.rigid.mates_from_any_marker || !segments.empty())) {
            rigid_segment_fill(take, segments, options.rigid, options.threads);
            count_new(take, seen, &MarkerCleaning::by_segment, report.markers);
        }
        rts_fill(take, options.gap_fill);
        count_new(take, seen, &MarkerCleaning::by_smoother, report.markers);
    }
    for (std::size_t m = 0; m < take.marker_count(); ++m) {
        MarkerCleaning& c = report.markers[m];
        c.missing_after = c.missing_before - c.by_segment - c.by_smoother;
        report.total.missing_before += c.missing_before;
        report.total.rejected += c.rejected;
        report.total.by_segment += c.by_segment;
        report.total.by_smoother += c.by_smoother;
        report.total.missing_after += c.missing_after;
    }
    if (options.fill_gaps) {
        std::ostringstream s;
        s << "cleaning: " << report.total.by_segment + report.total.by_smoother << " missing samples filled ("
          << report.total.by_segment << " from rigid segments, " << report.total.by_smoother
          << " by the RTS smoother, gaps up to " << options.gap_fill.max_gap_s << " s)";
        if (report.total.missing_after > 0) s << ", " << report.total.missing_after << " left missing";
        report.notes.push_back(s.str());
    }
    if (options.low_pass) {
        zero_phase_lowpass(take, options.low_pass_filter);
        report.low_passed = true;
        std::ostringstream s;
        s << "cleaning: zero-phase Butterworth low-pass, " << options.low_pass_filter.cutoff_hz << " Hz, order "
          << options.low_pass_filter.order << " per pass";
        report.notes.push_back(s.str());
    }
    return report;
}

std::string cleaning_report_json(const MarkerTake& take, const CleaningReport& r, const CleaningOptions& options,
                                 const std::string& input, const std::string& output) {
    auto counts = [](const MarkerCleaning& c) {
        return nlohmann::ordered_json{{"missing_before", c.missing_before},
                                      {"rejected", c.rejected},
                                      {"by_segment", c.by_segment},
                                      {"by_smoother", c.by_smoother},
                                      {"missing_after", c.missing_after}};
    };
    nlohmann::ordered_json j;
    j["input"] = input;
    j["output"] = output;
    j["frames"] = take.frame_count();
    j["rate_hz"] = take.rate_hz();
    j["options"] = describe_cleaning(options);
    j["total"] = counts(r.total);
    j["markers"] = nlohmann::ordered_json::object();
    for (std::size_t m = 0; m < r.markers.size() && m < take.marker_count(); ++m)
        j["markers"][take.names()[m]] = counts(r.markers[m]);
    // The rejected samples themselves, by frame (the file's numbering), at most 100 of them.
    j["rejected_samples"] = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < r.samples.samples.size() && i < 100; ++i) {
        const ImpossibleSample& s = r.samples.samples[i];
        j["rejected_samples"].push_back({{"marker", take.names()[s.marker]},
                                         {"frame", take.first_frame + s.frame},
                                         {"kind", impossible_kind_name(s.kind)},
                                         {"why", describe_impossible(take, s)}});
    }
    j["low_passed"] = r.low_passed;
    j["notes"] = r.notes;
    j["reader_warnings"] = take.provenance.warnings;
    return j.dump(2) + "\n";
}

std::string describe_cleaning(const CleaningOptions& options) {
    std::ostringstream s;
    s << "gaps: ";
    if (!options.fill_gaps) s << "left missing";
    else if (!options.rigid_fill) s << "RTS up to " << options.gap_fill.max_gap_s << " s";
    else
        s << "segments (" << fill_quality_name(options.rigid) << ") then RTS up to " << options.gap_fill.max_gap_s
          << " s";
    s << "; low-pass: ";
    if (!options.low_pass) s << "none";
    else {
        s << "zero-phase " << options.low_pass_filter.cutoff_hz << " Hz, order " << options.low_pass_filter.order
          << " per pass";
        if (options.low_pass_filter.correct_cutoff_for_two_passes) s << ", cutoff corrected for two passes";
    }
    // The sample check is named only when it differs from the default, so that the line of a
    // default run (and a batch's --resume record of it) reads as before the check existed.
    const SampleCheckOptions d;
    if (options.samples.enabled != d.enabled || options.samples.max_speed_m_s != d.max_speed_m_s ||
        options.samples.volume_margin_m != d.volume_margin_m)
        s << "; " << describe_sample_check(options.samples);
    return s.str();
}

}  // namespace mimic::capture
