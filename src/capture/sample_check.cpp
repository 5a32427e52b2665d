#include "sample_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace mimic::capture {

namespace {

// At most this many samples per axis enter the quantiles: beyond it a regular stride picks them, so
// a long take costs a bounded sort (the quantiles of a million samples are as good as of all).
constexpr std::size_t max_pooled = 1u << 20;

double quantile(std::vector<double>& values, double q) {
    const std::size_t k = std::min(values.size() - 1, std::size_t(q * double(values.size() - 1) + 0.5));
    std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
    return values[k];
}

CaptureVolume measure_volume(const MarkerTake& take, const SampleCheckOptions& o) {
    CaptureVolume v;
    const std::size_t samples = take.frame_count() * take.marker_count();
    const std::size_t stride = std::max<std::size_t>(1, samples / max_pooled);
    std::array<std::vector<double>, 3> pool;
    for (std::size_t s = 0; s < samples; s += stride) {
        const std::size_t f = s / take.marker_count(), m = s % take.marker_count();
        if (!take.visible(f, m)) continue;
        for (int a = 0; a < 3; ++a) pool[std::size_t(a)].push_back(take.at(f, m)[a]);
    }
    if (pool[0].empty()) return v;
    v.valid = true;
    for (int a = 0; a < 3; ++a) {
        auto& values = pool[std::size_t(a)];
        const double low = quantile(values, o.volume_quantile), high = quantile(values, 1.0 - o.volume_quantile);
        const double widen = (high - low) + o.volume_margin_m;
        v.low[a] = low - widen;
        v.high[a] = high + widen;
    }
    return v;
}

// How far `p` lies outside the box (0 inside), scaled so that a coordinate of 1e305 m does not
// overflow the squares.
double outside_by(const CaptureVolume& v, const Eigen::Vector3d& p) {
    Eigen::Vector3d d;
    for (int a = 0; a < 3; ++a) d[a] = std::max({v.low[a] - p[a], p[a] - v.high[a], 0.0});
    const double big = d.maxCoeff();
    return big > 0.0 ? big * (d / big).norm() : 0.0;
}

// Per marker, the track (its visible samples not already flagged) is cut into runs wherever two
// consecutive samples lie farther apart, on some axis, than a body point travels between them
// (max_speed x the time between them, plus the tolerance): within a run every step is possible.
// A run longer than max_spike_s is the marker's real track. A short run between two such runs
// that join up (the step from the one to the other is possible over the time between them) is a
// glitch: its samples jumped off the track and back. So are short runs before the first long run
// or after the last one. Two long runs that do not join (the marker relabelled mid-take, say)
// leave what lies between them alone: nothing says which side is right.
void check_speed(const MarkerTake& take, const SampleCheckOptions& o, const std::vector<std::uint8_t>& flagged,
                 std::vector<ImpossibleSample>& out) {
    const double dt = take.rate_hz() > 0.0 ? 1.0 / take.rate_hz() : 0.0;
    if (!(dt > 0.0) || !(o.max_speed_m_s > 0.0)) return;
    const std::size_t longest_spike = std::max<std::size_t>(1, std::size_t(o.max_spike_s * take.rate_hz()));
    std::vector<std::size_t> track, run_start;
    for (std::size_t m = 0; m < take.marker_count(); ++m) {
        track.clear();
        for (std::size_t f = 0; f < take.frame_count(); ++f)
            if (take.visible(f, m) && !flagged[f * take.marker_count() + m]) track.push_back(f);
        if (track.size() < 2) continue;
        // The largest per-axis step from sample a to sample b of the track, and what a body allows.
        auto step = [&](std::size_t a, std::size_t b) {
            return (take.at(track[b], m) - take.at(track[a], m)).cwiseAbs().maxCoeff();
        };
        auto allowed = [&](std::size_t a, std::size_t b) {
            return o.max_speed_m_s * double(track[b] - track[a]) * dt + o.speed_tolerance_m;
        };
        run_start.assign(1, 0);
        for (std::size_t k = 1; k < track.size(); ++k)
            if (!(step(k - 1, k) <= allowed(k - 1, k))) run_start.push_back(k);
        if (run_start.size() == 1) continue;  // one run: every step possible
        run_start.push_back(track.size());
        const std::size_t runs = run_start.size() - 1;
        auto is_long = [&](std::size_t r) { return run_start[r + 1] - run_start[r] > longest_spike; };
        // Flags run r, which jumped off the track from sample `from` (a neighbour on a long run).
        auto flag = [&](std::size_t r, std::size_t from) {
            const std::size_t entry = from < run_start[r] ? run_start[r] : run_start[r + 1] - 1;
            const std::size_t a = std::min(from, entry), b = std::max(from, entry);
            for (std::size_t k = run_start[r]; k < run_start[r + 1]; ++k) {
                ImpossibleSample s;
                s.frame = track[k];
                s.marker = m;
                s.kind = ImpossibleKind::too_fast;
                s.allowed_m = allowed(a, b);
                s.excess_m = step(a, b) - s.allowed_m;
                s.window_s = double(track[b] - track[a]) * dt;
                out.push_back(s);
            }
        };
        std::size_t previous_long = runs;  // none yet
        for (std::size_t r = 0; r < runs; ++r) {
            if (!is_long(r)) continue;
            if (previous_long == runs) {
                for (std::size_t q = 0; q < r; ++q) flag(q, run_start[r]);  // before the first long run
            } else if (r > previous_long + 1) {
                const std::size_t a = run_start[previous_long + 1] - 1, b = run_start[r];
                if (step(a, b) <= allowed(a, b))
                    for (std::size_t q = previous_long + 1; q < r; ++q) flag(q, a);
            }
            previous_long = r;
        }
        if (previous_long != runs)
            for (std::size_t q = previous_long + 1; q < runs; ++q) flag(q, run_start[previous_long + 1] - 1);
    }
}

std::string distance(double metres) {
    char buf[64];
    if (!std::isfinite(metres) || metres >= 1e9) std::snprintf(buf, sizeof buf, "%.3g m", metres);
    else if (metres >= 1000.0) std::snprintf(buf, sizeof buf, "%.2f km", metres / 1000.0);
    else if (metres >= 1.0) std::snprintf(buf, sizeof buf, "%.2f m", metres);
    else std::snprintf(buf, sizeof buf, "%.1f mm", metres * 1000.0);
    return buf;
}

}  // namespace

const char* impossible_kind_name(ImpossibleKind kind) {
    switch (kind) {
        case ImpossibleKind::non_finite: return "non-finite";
        case ImpossibleKind::outside_volume: return "outside the volume";
        case ImpossibleKind::too_fast: return "too fast";
    }
    return "?";
}

SampleCheck check_samples(const MarkerTake& take, const SampleCheckOptions& options) {
    SampleCheck c;
    c.per_marker.assign(take.marker_count(), 0);
    if (!options.enabled) return c;
    const std::size_t markers = take.marker_count();
    std::vector<std::uint8_t> flagged(take.frame_count() * markers, 0);
    for (const auto& r : take.non_finite) {
        if (r.frame >= take.frame_count() || r.marker >= markers) continue;
        flagged[r.frame * markers + r.marker] = 1;
        c.samples.push_back({r.frame, r.marker, ImpossibleKind::non_finite, 0.0, 0.0, 0.0});
    }
    c.volume = measure_volume(take, options);
    if (c.volume.valid)
        for (std::size_t f = 0; f < take.frame_count(); ++f)
            for (std::size_t m = 0; m < markers; ++m) {
                if (!take.visible(f, m)) continue;
                const double d = outside_by(c.volume, take.at(f, m));
                if (!(d > 0.0)) continue;
                flagged[f * markers + m] = 1;
                c.samples.push_back({f, m, ImpossibleKind::outside_volume, d, 0.0, 0.0});
            }
    check_speed(take, options, flagged, c.samples);
    std::sort(c.samples.begin(), c.samples.end(), [](const ImpossibleSample& a, const ImpossibleSample& b) {
        return a.frame != b.frame ? a.frame < b.frame : a.marker < b.marker;
    });
    for (const auto& s : c.samples) {
        ++c.per_marker[s.marker];
        ++c.per_kind[std::size_t(s.kind)];
    }
    return c;
}

std::size_t reject_samples(MarkerTake& take, const SampleCheck& check) {
    std::size_t visible = 0;
    for (const auto& s : check.samples) {
        visible += take.visible(s.frame, s.marker);
        take.set_missing(s.frame, s.marker);
        take.mark_filled(s.frame, s.marker, false);
    }
    return visible;
}

std::string describe_impossible(const MarkerTake& take, const ImpossibleSample& s) {
    std::ostringstream out;
    char time[32];
    std::snprintf(time, sizeof time, "%.3f s", take.rate_hz() > 0 ? double(s.frame) / take.rate_hz() : 0.0);
    out << (s.marker < take.marker_count() ? take.names()[s.marker] : std::string("?")) << ", frame "
        << take.first_frame + s.frame << " (" << time << "): ";
    switch (s.kind) {
        case ImpossibleKind::non_finite: out << "a non-finite coordinate in the file"; break;
        case ImpossibleKind::outside_volume: out << distance(s.excess_m) << " outside the take's capture volume"; break;
        case ImpossibleKind::too_fast: {
            char ms[32];
            std::snprintf(ms, sizeof ms, "%.0f ms", s.window_s * 1000.0);
            out << "a jump of " << distance(s.excess_m + s.allowed_m) << " off its track in " << ms
                << ", more than a body moves (" << distance(s.allowed_m) << ")";
            break;
        }
    }
    return out.str();
}

std::string impossible_summary(const MarkerTake& take, const SampleCheck& check, std::size_t listed) {
    if (check.samples.empty()) return "";
    std::ostringstream out;
    const std::size_t n = check.samples.size();
    out << n << (n == 1 ? " impossible sample" : " impossible samples") << " treated as missing (";
    bool first = true;
    for (std::size_t k = 0; k < 3; ++k) {
        if (check.per_kind[k] == 0) continue;
        out << (first ? "" : ", ") << check.per_kind[k] << " " << impossible_kind_name(ImpossibleKind(k));
        first = false;
    }
    out << "): ";
    for (std::size_t i = 0; i < n && i < listed; ++i) out << (i ? "; " : "") << describe_impossible(take, check.samples[i]);
    if (n > listed) out << "; and " << n - listed << " more";
    return out.str();
}

std::string describe_sample_check(const SampleCheckOptions& o) {
    if (!o.enabled) return "samples: not checked";
    std::ostringstream s;
    s << "samples: checked (" << o.max_speed_m_s << " m/s, volume margin " << o.volume_margin_m << " m)";
    return s.str();
}

}  // namespace mimic::capture
