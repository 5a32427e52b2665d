#include "src/balance/stepping_plan.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "src/balance/cart_table_exact.hpp"

namespace mimic::balance {

namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

void add_corners(const FootPose& f, const SoleRectangle& sole, std::array<Eigen::Vector2d, 8>& pts, std::size_t& n) {
    const double c = std::cos(f.yaw), s = std::sin(f.yaw);
    for (const double sx : {-0.5, 0.5})
        for (const double sy : {-0.5, 0.5}) {
            const double lx = sole.center.x() + sx * sole.length, ly = sole.center.y() + sy * sole.width;
            pts[n++] = Eigen::Vector2d(f.x + c * lx - s * ly, f.y + s * lx + c * ly);
        }
}

}  // namespace

SupportPolygon support_polygon(const FootPose* left, const FootPose* right, const SoleRectangle& sole) {
    std::array<Eigen::Vector2d, 8> pts;
    std::size_t n = 0;
    if (left) add_corners(*left, sole, pts, n);
    if (right) add_corners(*right, sole, pts, n);
    // Insertion sort by x then y (at most 8 points; std::sort here trips g++ 12's array-bounds
    // false positive).
    for (std::size_t i = 1; i < n; ++i)
        for (std::size_t j = i; j > 0; --j) {
            const Eigen::Vector2d& a = pts[j - 1];
            const Eigen::Vector2d& b = pts[j];
            if (!(b.x() < a.x() || (b.x() == a.x() && b.y() < a.y()))) break;
            std::swap(pts[j - 1], pts[j]);
        }
    SupportPolygon out;
    if (n < 3) return out;
    // Andrew's monotone chain into a fixed buffer (at most 2n points before the last is dropped).
    std::array<Eigen::Vector2d, 17> hull;
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
        hull[k++] = pts[i];
    }
    for (std::size_t i = n - 1, t = k + 1; i-- > 0;) {
        while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
        hull[k++] = pts[i];
    }
    out.count = std::uint8_t(std::min<std::size_t>(8, k - 1));
    for (std::size_t i = 0; i < out.count; ++i) out.corner[i] = hull[i];
    return out;
}

SteppingPlan plan_stepping(const FootSamples& left, const FootSamples& right, double rate_hz, const RobotFeet& feet,
                           const FootstepLimits& limits, const SteppingOptions& options) {
    SteppingPlan plan;
    plan.rate_hz = rate_hz;
    plan.phases = detect_stance_phases(left, right, rate_hz, options.stances);
    const StancePhases& ph = plan.phases;
    const std::size_t n = ph.phase.size();
    for (const std::string& note : ph.notes) plan.notes.push_back(note);

    // Positions in the floor's frame (the belt's on a treadmill; stance_phases.hpp).
    const std::vector<Eigen::Vector3d> lp = ground_positions(left, n, rate_hz, ph.floor_velocity);
    const std::vector<Eigen::Vector3d> rp = ground_positions(right, n, rate_hz, ph.floor_velocity);
    // The placement: the human's first footprints (their middle and mean yaw) onto the robot's
    // starting soles (footprints.hpp); a foot without footprints: its first held sample.
    const std::vector<Footprint> raw = human_footprints(ph, lp, left.forward, rp, right.forward);
    const auto first_human = [&](Foot foot, const std::vector<Eigen::Vector3d>& held) {
        for (const Footprint& f : raw)
            if (f.foot == foot) return f.human;
        return held.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(held.front().x(), held.front().y(), 0.0);
    };
    plan.placement = placement_from_start(first_human(Foot::left, lp), first_human(Foot::right, rp), feet.left_start,
                                          feet.right_start);
    plan.footprints = human_footprints(ph, lp, left.forward, rp, right.forward, plan.placement);
    plan.footprints_adjusted = make_feasible(plan.footprints, limits, feet.sole);
    bool has[2] = {false, false};
    for (const Footprint& f : plan.footprints) {
        has[int(f.foot)] = true;
        if (!f.adjusted.empty())
            plan.notes.push_back("footprint " + std::to_string(f.index) + " (" + foot_name(f.foot) + "): " + f.adjusted);
    }
    plan.steps = plan.footprints.size() - std::size_t(has[0]) - std::size_t(has[1]);

    const FootPose lstart{feet.left_start.x(), feet.left_start.y(), 0.0, feet.left_start.z()};
    const FootPose rstart{feet.right_start.x(), feet.right_start.y(), 0.0, feet.right_start.z()};
    const std::vector<FootPose> lf = foot_trajectory(plan.footprints, Foot::left, lp, ph.left_floor_z, options.swing, lstart);
    const std::vector<FootPose> rf = foot_trajectory(plan.footprints, Foot::right, rp, ph.right_floor_z, options.swing, rstart);
    // The ZMP reference over the lead-in and the take: the lead-in is standing in the take's first
    // phase on the first footprints, which then start L frames earlier.
    const std::size_t L = n > 0 && options.lead_in_s > 0 ? std::size_t(std::lround(options.lead_in_s * rate_hz)) : 0;
    StancePhases ext;
    ext.rate_hz = rate_hz;
    ext.phase.reserve(L + n);
    ext.phase.assign(L, n > 0 ? ph.phase[0] : SupportPhase::double_support);
    ext.phase.insert(ext.phase.end(), ph.phase.begin(), ph.phase.end());
    std::vector<Footprint> ext_prints = plan.footprints;
    for (Footprint& f : ext_prints) {
        f.end_frame += L;
        f.begin_frame = f.begin_frame == 0 ? 0 : f.begin_frame + L;
    }
    const std::vector<Eigen::Vector2d> zref = zmp_reference(ext, ext_prints, feet.sole, options.zmp);

    const PreviewOptions& po = options.preview;
    const Eigen::Vector2d* c0 = options.com_start ? &*options.com_start : nullptr;
    // Both solvers see the reference held for another L frames past the end, so that the exact
    // solution's end condition (the CoM on the reference) is as far out as the preview's padding.
    std::vector<Eigen::Vector2d> padded;
    padded.reserve(zref.size() + L);
    padded = zref;
    if (!zref.empty()) padded.insert(padded.end(), L, zref.back());
    const ComTrajectory preview = preview_com(padded, rate_hz, po, c0);
    const ComTrajectory exact = cart_table_exact(padded, rate_hz, po.com_height_m, po.gravity);
    const ComTrajectory& com = options.com_method == ComMethod::preview ? preview : exact;

    plan.frames.resize(n);
    plan.lead_in.resize(L);
    double sq = 0.0;
    for (std::size_t k = 0; k < L + n; ++k) {
        const std::size_t i = k < L ? 0 : k - L;
        SteppingFrame& fr = k < L ? plan.lead_in[k] : plan.frames[i];
        fr.phase = ph.phase[i], fr.segment = ph.segment[i];
        fr.left = lf[i], fr.right = rf[i];
        fr.support = support_polygon(ph.left_contact[i] ? &lf[i] : nullptr, ph.right_contact[i] ? &rf[i] : nullptr, feet.sole);
        fr.zmp_ref = zref[k];
        fr.com = com.com[k], fr.com_velocity = com.velocity[k], fr.zmp = com.zmp[k];
        plan.com_other_method_max_m = std::max(plan.com_other_method_max_m, (preview.com[k] - exact.com[k]).norm());
        if (k < L) continue;
        const double e = (fr.zmp - fr.zmp_ref).norm();
        sq += e * e;
        plan.zmp_tracking_max_m = std::max(plan.zmp_tracking_max_m, e);
    }
    plan.zmp_tracking_rms_m = n > 0 ? std::sqrt(sq / double(n)) : 0.0;
    return plan;
}

}  // namespace mimic::balance
