#include "floor_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "formats/format_error.hpp"
#include "src/hn/landmarks.hpp"

namespace mimic::hn {

namespace {

struct KeyLandmarks {
    int head = -1, left_foot = -1, right_foot = -1, left_heel = -1, left_toe = -1, right_heel = -1, right_toe = -1;
    std::vector<int> moving;  // landmarks whose speed decides "standing still" (not the hands: a
                              // performer may gesture while standing)
};

KeyLandmarks key_landmarks(const ResolvedMarkerSet& set) {
    KeyLandmarks k;
    k.head = set.landmark_index("head_centre");
    k.left_foot = set.landmark_index("left_foot");
    k.right_foot = set.landmark_index("right_foot");
    k.left_heel = set.landmark_index("left_heel");
    k.left_toe = set.landmark_index("left_toe");
    k.right_heel = set.landmark_index("right_heel");
    k.right_toe = set.landmark_index("right_toe");
    for (const char* name : {"head_centre", "pelvis_centre", "left_foot", "right_foot"}) {
        const int i = set.landmark_index(name);
        if (i >= 0 && !set.landmark_markers[std::size_t(i)].empty()) k.moving.push_back(i);
    }
    return k;
}

bool landmark_at(const MarkerTake& take, const ResolvedMarkerSet& set, int landmark, std::size_t frame,
                 Eigen::Vector3d& out) {
    if (landmark < 0) return false;
    const double* f = take.positions().data() + frame * take.marker_count() * 3;
    return landmark_position(f, set.landmark_markers[std::size_t(landmark)], out);
}

// Largest speed of the key landmarks at each frame, +inf where one is unseen. The difference spans
// +-40 ms rather than one frame so that 1 mm of marker noise at 120 Hz does not read as motion.
std::vector<double> motion_per_frame(const MarkerTake& take, const ResolvedMarkerSet& set, const KeyLandmarks& k,
                                     std::size_t frames) {
    std::vector<double> motion(frames, std::numeric_limits<double>::infinity());
    const std::size_t h = std::max<std::size_t>(1, std::size_t(std::lround(0.04 * take.rate_hz())));
    if (frames < 2 * h + 1) return motion;
    const double span = 2.0 * double(h) / take.rate_hz();
    for (std::size_t f = h; f + h < frames; ++f) {
        double worst = 0.0;
        bool seen = !k.moving.empty();
        for (int l : k.moving) {
            Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = a;
            if (!landmark_at(take, set, l, f - h, a) || !landmark_at(take, set, l, f + h, b)) {
                seen = false;
                break;
            }
            worst = std::max(worst, (b - a).norm() / span);
        }
        if (seen) motion[f] = worst;
    }
    return motion;
}

std::string axis_name(int axis, double sign) {
    return std::string(sign > 0 ? "+" : "-") + char('x' + axis);
}

}  // namespace

FloorCalibration calibrate_floor(const MarkerTake& take, const ResolvedMarkerSet& set,
                                 const CalibrationOptions& options) {
    const std::string& file = take.provenance.file;
    if (take.frame_count() < 3 || !(take.rate_hz() > 0))
        throw FormatError(file, "calibration needs at least 3 frames and a positive rate");
    const KeyLandmarks k = key_landmarks(set);
    FloorCalibration c;

    // 1. Standing interval: the first window of stand_window_s in the first stand_search_s where every
    //    key landmark is seen and slower than stand_speed_mps; otherwise the least-moving window.
    const std::size_t window = std::max<std::size_t>(3, std::size_t(std::lround(options.stand_window_s * take.rate_hz())));
    const std::size_t search = std::min(take.frame_count(),
                                        std::max(window + 2, std::size_t(std::lround(options.stand_search_s * take.rate_hz()))));
    const std::vector<double> motion = motion_per_frame(take, set, k, search);
    const std::size_t w = std::min(window, search - 2);
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_start = 0;
    for (std::size_t s = 0; s + w <= search; ++s) {
        const double worst = *std::max_element(motion.begin() + long(s), motion.begin() + long(s + w));
        if (worst < options.stand_speed_mps) {
            best = worst;
            best_start = s;
            c.standing_found = true;
            break;
        }
        if (worst < best) best = worst, best_start = s;
    }
    if (!std::isfinite(best))
        throw FormatError(file, "calibration: no window of " + std::to_string(w) + " frames in the first " +
                                    std::to_string(search) + " frames where the head, pelvis and both feet are all seen");
    c.stand_begin = best_start;
    c.stand_end = best_start + w;
    if (!c.standing_found) {
        std::ostringstream s;
        s << "no standing interval at the start: frames " << c.stand_begin << "-" << c.stand_end
          << " were the stillest (landmarks up to " << best << " m/s)";
        c.notes.push_back(s.str());
    }

    // Mean landmark positions over the standing interval.
    auto mean_of = [&](int landmark, Eigen::Vector3d& out) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero(), p = sum;
        std::size_t n = 0;
        for (std::size_t f = c.stand_begin; f < c.stand_end; ++f)
            if (landmark_at(take, set, landmark, f, p)) sum += p, ++n;
        if (n == 0) return false;
        out = sum / double(n);
        return true;
    };
    Eigen::Vector3d head = Eigen::Vector3d::Zero(), lfoot = head, rfoot = head;
    if (!mean_of(k.head, head) || !mean_of(k.left_foot, lfoot) || !mean_of(k.right_foot, rfoot))
        throw FormatError(file, "calibration needs the head and both feet in the standing interval");

    // 2. Up axis: lab frames are Y-up or Z-up; the head-above-feet vector tells which. Anything else
    //    (head beside or below the feet) means the performer is not upright at the start.
    const Eigen::Vector3d rise = head - 0.5 * (lfoot + rfoot);
    int axis = 2;
    for (int a = 0; a < 3; ++a)
        if (std::abs(rise[a]) > std::abs(rise[axis])) axis = a;
    const double tilt_deg = std::acos(std::clamp(std::abs(rise[axis]) / rise.norm(), 0.0, 1.0)) * 180.0 / std::numbers::pi;
    if (axis == 0 || rise[axis] < 0 || tilt_deg > 30.0) {
        std::ostringstream s;
        s << "calibration: the performer is not upright in frames " << c.stand_begin << "-" << c.stand_end
          << " (head-above-feet vector along " << axis_name(axis, rise[axis]) << ", " << tilt_deg
          << " deg off that axis; expected +z or +y): lying down, or an unusual lab frame";
        throw FormatError(file, s.str());
    }
    c.up_axis = axis_name(axis, 1.0);
    Eigen::Vector3d up = Eigen::Vector3d::Zero();
    up[axis] = 1.0;
    auto horizontal = [&](const Eigen::Vector3d& v) { return Eigen::Vector3d(v - v.dot(up) * up); };

    // 3. Floor frame. Forward hint: mean heel -> toe direction of both feet.
    Eigen::Vector3d forward_hint = Eigen::Vector3d::Zero(), a = forward_hint, b = forward_hint;
    if (mean_of(k.left_heel, a) && mean_of(k.left_toe, b)) forward_hint += horizontal(b - a).normalized();
    if (mean_of(k.right_heel, a) && mean_of(k.right_toe, b)) forward_hint += horizontal(b - a).normalized();
    Eigen::Vector3d y = horizontal(lfoot - rfoot);
    if (forward_hint.norm() < 1e-9) throw FormatError(file, "calibration: the feet have no heel-to-toe direction");
    forward_hint.normalize();
    // Feet side by side (standing): y along the feet, as in the thesis. Feet one before the other
    // (the take starts walking): y from the foot directions instead.
    c.feet_line_used = y.norm() > 0.05 && std::abs(y.normalized().dot(forward_hint)) < std::sin(30.0 * std::numbers::pi / 180.0);
    if (c.feet_line_used) {
        y.normalize();
        if (y.cross(up).dot(forward_hint) < 0) {
            c.notes.push_back("calibration: the left foot is right of the right foot (labels swapped?)");
        }
    } else {
        y = up.cross(forward_hint).normalized();
        c.notes.push_back("calibration: feet not side by side at the start; forward taken from the feet directions");
    }
    const Eigen::Vector3d x = y.cross(up).normalized();
    c.rotation.row(0) = x.transpose();
    c.rotation.row(1) = up.cross(x).transpose();
    c.rotation.row(2) = up.transpose();

    // Floor height: the lowest foot marker over the standing interval.
    double floor = std::numeric_limits<double>::infinity();
    double top = -std::numeric_limits<double>::infinity();
    auto markers_of = [&](int landmark) -> const std::vector<int>& {
        static const std::vector<int> none;
        return landmark < 0 ? none : set.landmark_markers[std::size_t(landmark)];
    };
    for (std::size_t f = c.stand_begin; f < c.stand_end; ++f) {
        for (int l : {k.left_foot, k.right_foot, k.left_heel, k.left_toe, k.right_heel, k.right_toe})
            for (int m : markers_of(l))
                if (take.visible(f, std::size_t(m))) floor = std::min(floor, take.at(f, std::size_t(m)).dot(up));
        for (int m : markers_of(k.head))
            if (take.visible(f, std::size_t(m))) top = std::max(top, take.at(f, std::size_t(m)).dot(up));
    }
    const Eigen::Vector3d mid = 0.5 * (lfoot + rfoot);
    c.origin = horizontal(mid) + floor * up;

    // 4. Height and scale (thesis 5.1: positions scaled by robot height / performer height).
    c.performer_height_m = top - floor + set.profile.head_top_offset_m;
    if (!(c.performer_height_m > 0.5 && c.performer_height_m < 2.6)) {
        std::ostringstream s;
        s << "calibration: performer height " << c.performer_height_m
          << " m is not plausible (0.5-2.6 m): wrong units or marker set?";
        throw FormatError(file, s.str());
    }
    c.scale = options.target_height_m > 0 ? options.target_height_m / c.performer_height_m : 1.0;
    return c;
}

void apply_calibration(const FloorCalibration& calibration, MarkerTake& take) {
    std::vector<double>& p = take.positions();
    for (std::size_t i = 0; i + 2 < p.size(); i += 3) {
        Eigen::Map<Eigen::Vector3d> v(&p[i]);
        if (std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2])) v = calibration.to_floor(v);
    }
}

}  // namespace mimic::hn
