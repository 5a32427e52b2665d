#include "src/balance/stance_phases.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <locale>
#include <stdexcept>

#include "formats/atomic_file.hpp"

namespace mimic::balance {

const char* support_phase_name(SupportPhase p) {
    switch (p) {
        case SupportPhase::double_support: return "DSS";
        case SupportPhase::left_support: return "LFSS";
        case SupportPhase::right_support: return "RFSS";
        case SupportPhase::flight: return "flight";
    }
    return "?";
}

const char* basic_segment_name(BasicSegment s) {
    switch (s) {
        case BasicSegment::start_lfss: return "START_LFSS";
        case BasicSegment::start_rfss: return "START_RFSS";
        case BasicSegment::lfss_to_dss: return "LFSS_TO_DSS";
        case BasicSegment::lfss_to_rfss: return "LFSS_TO_RFSS";
        case BasicSegment::rfss_to_dss: return "RFSS_TO_DSS";
        case BasicSegment::rfss_to_lfss: return "RFSS_TO_LFSS";
        case BasicSegment::dss_lfss: return "DSS_LFSS";
        case BasicSegment::dss_rfss: return "DSS_RFSS";
        case BasicSegment::dss_end: return "DSS_END";
        case BasicSegment::lfss_end: return "LFSS_END";
        case BasicSegment::rfss_end: return "RFSS_END";
        case BasicSegment::start_end: return "START_END";
    }
    return "?";
}

const char* foot_name(Foot f) { return f == Foot::left ? "left" : "right"; }

FootSamples foot_samples_from_hn(const std::vector<hn::HnFrame>& hn, Foot foot) {
    const hn::HnElement p = foot == Foot::left ? hn::HnElement::left_foot : hn::HnElement::right_foot;
    const hn::HnElement v = foot == Foot::left ? hn::HnElement::left_foot_forward : hn::HnElement::right_foot_forward;
    FootSamples out;
    out.position.reserve(hn.size()), out.forward.reserve(hn.size()), out.valid.reserve(hn.size());
    for (const hn::HnFrame& f : hn) {
        out.position.push_back(f[p]);
        out.forward.push_back(f.is_valid(v) ? Eigen::Vector2d(f[v].head<2>()) : Eigen::Vector2d::Zero());
        out.valid.push_back(f.is_valid(p) && f[p].allFinite() ? 1 : 0);
    }
    return out;
}

namespace {

bool sample_valid(const FootSamples& foot, std::size_t i) {
    if (i >= foot.position.size() || !foot.position[i].allFinite()) return false;
    return foot.valid.empty() || (i < foot.valid.size() && foot.valid[i] != 0);
}

std::vector<ContactInterval> intervals_of(const std::vector<std::uint8_t>& mask) {
    std::vector<ContactInterval> out;
    for (std::size_t i = 0; i < mask.size();) {
        if (!mask[i]) { ++i; continue; }
        std::size_t j = i;
        while (j < mask.size() && mask[j]) ++j;
        out.push_back({i, j});
        i = j;
    }
    return out;
}

std::vector<std::uint8_t> mask_of(const std::vector<ContactInterval>& intervals, std::size_t n) {
    std::vector<std::uint8_t> mask(n, 0);
    for (const ContactInterval& c : intervals) std::fill(mask.begin() + long(c.begin), mask.begin() + long(c.end), 1);
    return mask;
}

struct FootTrack {
    std::vector<double> height, speed;
    double floor_z = 0.0;
    std::vector<ContactInterval> contacts;
};

double floor_level(const std::vector<Eigen::Vector3d>& p, double percentile) {
    if (p.empty()) return 0.0;
    std::vector<double> z(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) z[i] = p[i].z();
    const std::size_t k = std::min(z.size() - 1, std::size_t(std::floor(percentile * double(z.size() - 1))));
    std::nth_element(z.begin(), z.begin() + long(k), z.end());
    return z[k];
}

std::size_t speed_half_window(const StancePhaseOptions& o, double rate) {
    return std::max<std::size_t>(1, std::size_t(std::lround(o.speed_half_window_s * rate)));
}

FootTrack track_foot(const FootSamples& foot, std::size_t n, double rate, const StancePhaseOptions& o,
                     const Eigen::Vector2d& floor_velocity) {
    FootTrack t;
    const std::vector<Eigen::Vector3d> p = ground_positions(foot, n, rate, floor_velocity);
    std::vector<double> z(n);
    for (std::size_t i = 0; i < n; ++i) z[i] = p[i].z();
    t.floor_z = floor_level(p, o.floor_percentile);
    const std::size_t h = speed_half_window(o, rate);
    t.height.resize(n), t.speed.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        t.height[i] = z[i] - t.floor_z;
        const std::size_t a = i >= h ? i - h : 0, b = std::min(n - 1, i + h);
        t.speed[i] = b > a ? (p[b] - p[a]).head<2>().norm() * rate / double(b - a) : 0.0;
    }
    // Hysteresis: enter contact below both land thresholds, leave above either lift threshold. The
    // first frame is judged by the land thresholds (a take may start in a swing).
    std::vector<std::uint8_t> contact(n, 0);
    bool in = n > 0 && t.height[0] < o.land_height_m && t.speed[0] < o.land_speed_mps;
    for (std::size_t i = 0; i < n; ++i) {
        if (i > 0) {
            in = in ? !(t.height[i] > o.lift_height_m || t.speed[i] > o.lift_speed_mps)
                    : (t.height[i] < o.land_height_m && t.speed[i] < o.land_speed_mps);
        }
        contact[i] = in ? 1 : 0;
    }
    // Minimum durations: close short gaps first (a contact broken by a noisy sample stays one),
    // then drop contacts that are still too short (a swing foot brushing the thresholds).
    std::vector<ContactInterval> c = intervals_of(contact);
    const double frame = 1.0 / rate, eps = 1e-9;
    std::vector<ContactInterval> merged;
    for (const ContactInterval& ci : c) {
        if (!merged.empty() && double(ci.begin - merged.back().end) * frame <= o.min_gap_s + eps)
            merged.back().end = ci.end;
        else
            merged.push_back(ci);
    }
    for (const ContactInterval& ci : merged)
        if (double(ci.end - ci.begin) * frame >= o.min_contact_s - eps) t.contacts.push_back(ci);
    return t;
}

// Index of the interval of `c` that contains frame f, or c.size().
std::size_t interval_at(const std::vector<ContactInterval>& c, std::size_t f) {
    for (std::size_t k = 0; k < c.size(); ++k)
        if (c[k].begin <= f && f < c[k].end) return k;
    return c.size();
}

// Bridges the first flight of the two contact lists; false when there is none.
bool bridge_first_flight(std::vector<ContactInterval>& left, std::vector<ContactInterval>& right, std::size_t n,
                         double rate, const StancePhaseOptions& o, std::vector<std::string>& notes) {
    const std::vector<std::uint8_t> lm = mask_of(left, n), rm = mask_of(right, n);
    std::size_t fa = 0;
    while (fa < n && (lm[fa] || rm[fa])) ++fa;
    if (fa == n) return false;
    std::size_t fb = fa;
    while (fb < n && !lm[fb] && !rm[fb]) ++fb;
    std::vector<ContactInterval>* sides[2] = {&left, &right};
    const auto ends_at = [&](const std::vector<ContactInterval>& c) {
        for (std::size_t k = 0; k < c.size(); ++k)
            if (c[k].end == fa) return k;
        return c.size();
    };
    const auto begins_at_or_after = [&](const std::vector<ContactInterval>& c) {
        for (std::size_t k = 0; k < c.size(); ++k)
            if (c[k].begin >= fb) return k;
        return c.size();
    };
    const std::size_t lk = ends_at(left), rk = ends_at(right);
    const std::size_t ln = begins_at_or_after(left), rn = begins_at_or_after(right);
    const auto time = [&](std::size_t f) { return std::to_string(double(f) / rate).substr(0, 5); };
    if (lk == left.size() && rk == right.size()) {
        // The take starts in flight: the first foot to land is taken as down from frame 0.
        const bool use_left = ln < left.size() && (rn == right.size() || left[ln].begin <= right[rn].begin);
        std::vector<ContactInterval>& c = use_left ? left : right;
        c[use_left ? ln : rn].begin = 0;
        notes.push_back("flight 0-" + time(fb) + " s at the start: the " + std::string(use_left ? "left" : "right") +
                        " foot, which lands first, is taken as down from the first frame");
        return true;
    }
    // The foot that lifted last keeps its contact (ties: the one that lands later, so the other
    // foot's landing ends the bridge instead of merging two stances).
    int keep;
    if (lk < left.size() && rk < right.size()) {
        const std::size_t l_land = ln < left.size() ? left[ln].begin : n, r_land = rn < right.size() ? right[rn].begin : n;
        keep = l_land >= r_land ? 0 : 1;
    } else {
        keep = lk < left.size() ? 0 : 1;
    }
    std::vector<ContactInterval>& kc = *sides[keep];
    std::vector<ContactInterval>& oc = *sides[1 - keep];
    const std::size_t k = keep == 0 ? lk : rk;
    const char* kname = keep == 0 ? "left" : "right";
    kc[k].end = fb;
    std::string note = "flight " + time(fa) + "-" + time(fb) + " s bridged: the " + kname + " foot stays down";
    if (k + 1 < kc.size() && kc[k + 1].begin <= fb) {
        kc[k].end = kc[k + 1].end;
        kc.erase(kc.begin() + long(k + 1));
        note += " (it lands first: its two stances merge)";
    } else if (fb < n && k + 1 < kc.size()) {
        // Its swing now starts at fb; when the other foot of a two-footed landing leaves it too
        // short, delay this foot's landing within its next stance and the other foot's stance.
        ContactInterval& next = kc[k + 1];
        const std::size_t min_swing = std::size_t(std::ceil(o.min_bridged_swing_s * rate - 1e-9));
        const std::size_t min_contact = std::size_t(std::ceil(o.min_contact_s * rate - 1e-9));
        const std::size_t other = interval_at(oc, fb);
        std::size_t want = std::min(fb + min_swing, next.end > min_contact ? next.end - min_contact : next.begin);
        if (other < oc.size()) want = std::min(want, oc[other].end);
        if (want > next.begin) {
            note += "; its landing is delayed " + time(next.begin) + " -> " + time(want) +
                    " s so that its swing is not a jump";
            next.begin = want;
        }
    }
    notes.push_back(note);
    return true;
}

}  // namespace

std::vector<Eigen::Vector3d> held_positions(const FootSamples& foot, std::size_t n) {
    std::vector<Eigen::Vector3d> out(n, Eigen::Vector3d::Zero());
    std::size_t first = 0;
    while (first < n && !sample_valid(foot, first)) ++first;
    if (first == n) return out;
    Eigen::Vector3d last = foot.position[first];
    for (std::size_t i = 0; i < n; ++i) {
        if (sample_valid(foot, i)) last = foot.position[i];
        out[i] = last;
    }
    return out;
}

std::vector<Eigen::Vector3d> ground_positions(const FootSamples& foot, std::size_t n, double rate,
                                              const Eigen::Vector2d& v) {
    std::vector<Eigen::Vector3d> p = held_positions(foot, n);
    if (v.x() != 0.0 || v.y() != 0.0)
        for (std::size_t i = 0; i < n; ++i) p[i].head<2>() -= v * (double(i) / rate);
    return p;
}

Eigen::Vector2d estimate_floor_velocity(const FootSamples& left, const FootSamples& right, double rate,
                                        const StancePhaseOptions& o) {
    // Frames of a foot flat on the floor: within 1.5 cm of its floor level (landing and push-off
    // frames, up to land_height_m, move relative to the belt and would bias the estimate).
    constexpr double kFlatHeight = 0.015;
    const std::size_t n = std::min(left.position.size(), right.position.size());
    const std::size_t h = speed_half_window(o, rate);
    std::vector<double> vx, vy;
    for (const FootSamples* f : {&left, &right}) {
        const std::vector<Eigen::Vector3d> p = held_positions(*f, n);
        const double floor_z = floor_level(p, o.floor_percentile);
        for (std::size_t i = h; i + h < n; ++i) {
            if (p[i].z() - floor_z >= kFlatHeight) continue;
            const Eigen::Vector2d v = (p[i + h] - p[i - h]).head<2>() * rate / double(2 * h);
            vx.push_back(v.x()), vy.push_back(v.y());
        }
    }
    if (vx.empty()) return Eigen::Vector2d::Zero();
    const auto median = [](std::vector<double>& a) {
        std::nth_element(a.begin(), a.begin() + long(a.size() / 2), a.end());
        return a[a.size() / 2];
    };
    const Eigen::Vector2d v(median(vx), median(vy));
    return v.norm() >= o.treadmill_min_speed_mps ? v : Eigen::Vector2d::Zero();
}

std::vector<BasicSegment> basic_segments(const std::vector<SupportPhase>& input) {
    const std::size_t n = input.size();
    std::vector<SupportPhase> phase(input);
    for (std::size_t i = 0; i < n; ++i)  // flight counts as the stance before it
        if (phase[i] == SupportPhase::flight) phase[i] = i > 0 ? phase[i - 1] : SupportPhase::double_support;
    std::vector<BasicSegment> out(n, BasicSegment::start_end);
    bool first = true;
    for (std::size_t i = 0; i < n;) {
        std::size_t j = i;
        while (j < n && phase[j] == phase[i]) ++j;
        const SupportPhase p = phase[i];
        const bool has_next = j < n;
        const SupportPhase q = has_next ? phase[j] : p;
        BasicSegment s = BasicSegment::start_end;
        if (p == SupportPhase::double_support) {
            if (first) s = !has_next ? BasicSegment::start_end
                           : q == SupportPhase::left_support ? BasicSegment::start_lfss : BasicSegment::start_rfss;
            else s = !has_next ? BasicSegment::dss_end
                     : q == SupportPhase::left_support ? BasicSegment::dss_lfss : BasicSegment::dss_rfss;
        } else if (p == SupportPhase::left_support) {
            s = !has_next ? BasicSegment::lfss_end
                : q == SupportPhase::double_support ? BasicSegment::lfss_to_dss : BasicSegment::lfss_to_rfss;
        } else {
            s = !has_next ? BasicSegment::rfss_end
                : q == SupportPhase::double_support ? BasicSegment::rfss_to_dss : BasicSegment::rfss_to_lfss;
        }
        std::fill(out.begin() + long(i), out.begin() + long(j), s);
        first = false;
        i = j;
    }
    return out;
}

StancePhases detect_stance_phases(const FootSamples& left, const FootSamples& right, double rate_hz,
                                  const StancePhaseOptions& options) {
    if (!(rate_hz > 0.0)) throw std::invalid_argument("detect_stance_phases: rate must be positive");
    if (left.position.size() != right.position.size())
        throw std::invalid_argument("detect_stance_phases: the feet have different frame counts");
    const std::size_t n = left.position.size();
    StancePhases out;
    out.rate_hz = rate_hz;
    out.floor_velocity = options.detect_treadmill ? estimate_floor_velocity(left, right, rate_hz, options)
                                                  : options.floor_velocity;
    if (options.detect_treadmill && out.floor_velocity.norm() > 0.0) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "treadmill: the stance feet move at (%.3f, %.3f) m/s; the feet are planned in the belt's frame",
                      out.floor_velocity.x(), out.floor_velocity.y());
        out.notes.push_back(buf);
    }
    FootTrack lt = track_foot(left, n, rate_hz, options, out.floor_velocity);
    FootTrack rt = track_foot(right, n, rate_hz, options, out.floor_velocity);
    out.left_floor_z = lt.floor_z, out.right_floor_z = rt.floor_z;
    out.left_height = std::move(lt.height), out.right_height = std::move(rt.height);
    out.left_speed = std::move(lt.speed), out.right_speed = std::move(rt.speed);
    out.left_detected = lt.contacts, out.right_detected = rt.contacts;

    const auto phases_of = [n](const std::vector<std::uint8_t>& l, const std::vector<std::uint8_t>& r) {
        std::vector<SupportPhase> p(n);
        for (std::size_t i = 0; i < n; ++i)
            p[i] = l[i] && r[i] ? SupportPhase::double_support
                   : l[i]       ? SupportPhase::left_support
                   : r[i]       ? SupportPhase::right_support
                                : SupportPhase::flight;
        return p;
    };
    out.detected = phases_of(mask_of(lt.contacts, n), mask_of(rt.contacts, n));
    out.flight_frames = std::size_t(std::count(out.detected.begin(), out.detected.end(), SupportPhase::flight));

    out.left = std::move(lt.contacts), out.right = std::move(rt.contacts);
    if (n > 0 && out.left.empty() && out.right.empty()) {
        // Never a contact (e.g. no valid foot sample): the robot stands on both feet throughout.
        out.left.push_back({0, n}), out.right.push_back({0, n});
        out.notes.push_back("no foot contact detected: both feet taken as down for the whole take");
    }
    for (std::size_t guard = 0; guard <= n && bridge_first_flight(out.left, out.right, n, rate_hz, options, out.notes);
         ++guard) {
    }
    out.left_contact = mask_of(out.left, n), out.right_contact = mask_of(out.right, n);
    out.phase = phases_of(out.left_contact, out.right_contact);
    out.segment = basic_segments(out.phase);
    return out;
}

void write_stances_csv(const std::string& path, const StancePhases& phases) {
    write_file_atomically(path, [&](std::ostream& out) {
        out.imbue(std::locale::classic());
        out.precision(9);
        out << "frame,time,phase,segment\n";
        for (std::size_t i = 0; i < phases.phase.size(); ++i)
            out << i << ',' << double(i) / phases.rate_hz << ',' << support_phase_name(phases.phase[i]) << ','
                << basic_segment_name(phases.segment[i]) << '\n';
    });
}

}  // namespace mimic::balance
