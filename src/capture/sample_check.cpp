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

double median_of(std::vector<double>& values) {
    const std::size_t n = values.size();
    std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(n / 2), values.end());
    const double upper = values[n / 2];
    if (n % 2) return upper;
    return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + std::ptrdiff_t(n / 2)));
}

// Per marker, each sample against the per-axis median of its track's neighbours (`speed_neighbours`
// visible samples on each side, the sample itself included). A real sample is never flagged while
// more than half of its window is real: every real neighbour lies, on each axis, within
// max_speed x (time to it) of the sample, so their median does too. A lone spike, or a short run
// of them, is far from the median that the real neighbours set.
void check_speed(const MarkerTake& take, const SampleCheckOptions& o, const std::vector<std::uint8_t>& flagged,
                 std::vector<ImpossibleSample>& out) {
    const double dt = take.rate_hz() > 0.0 ? 1.0 / take.rate_hz() : 0.0;
    if (!(dt > 0.0) || !(o.max_speed_m_s > 0.0)) return;
    const std::size_t h = o.speed_neighbours;
    std::vector<std::size_t> track;
    std::vector<double> axis;
    for (std::size_t m = 0; m < take.marker_count(); ++m) {
        track.clear();
        for (std::size_t f = 0; f < take.frame_count(); ++f)
            if (take.visible(f, m) && !flagged[f * take.marker_count() + m]) track.push_back(f);
        if (track.size() < 3) continue;  // nothing to compare a sample with
        for (std::size_t i = 0; i < track.size(); ++i) {
            const std::size_t lo = i >= h ? i - h : 0, hi = std::min(track.size() - 1, i + h);
            const double window_s = double(std::max(track[i] - track[lo], track[hi] - track[i])) * dt;
            const double allowed = o.max_speed_m_s * window_s + o.speed_tolerance_m;
            const Eigen::Vector3d p = take.at(track[i], m);
            double worst = 0.0;
            for (int a = 0; a < 3; ++a) {
                axis.clear();
                for (std::size_t j = lo; j <= hi; ++j) axis.push_back(take.at(track[j], m)[a]);
                worst = std::max(worst, std::abs(p[a] - median_of(axis)));
            }
            if (worst > allowed || std::isnan(worst)) {
                ImpossibleSample s;
                s.frame = track[i];
                s.marker = m;
                s.kind = ImpossibleKind::too_fast;
                s.excess_m = worst - allowed;
                s.allowed_m = allowed;
                s.window_s = window_s;
                out.push_back(s);
            }
        }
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
            out << distance(s.excess_m + s.allowed_m) << " from its track's neighbours within " << ms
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
