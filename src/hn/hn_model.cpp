#include "hn_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "src/hn/landmarks.hpp"

namespace mimic::hn {

namespace {

bool unit(const Eigen::Vector3d& v, Eigen::Vector3d& out) {
    const double n = v.norm();
    if (!(n > 1e-9) || !std::isfinite(n)) return false;
    out = v / n;
    return true;
}

double smoothstep(double t) {
    t = std::clamp(t, 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

}  // namespace

HnBuilder::HnBuilder(const ResolvedMarkerSet& set, const HnOptions& options)
    : set_(&set),
      straight_sin_(std::sin(options.straight_arm_deg * std::numbers::pi / 180.0)),
      bent_sin_(std::sin(std::max(options.bent_arm_deg, options.straight_arm_deg + 1e-3) * std::numbers::pi / 180.0)),
      landmark_(set.landmark_markers.size(), Eigen::Vector3d::Zero()),
      seen_(set.landmark_markers.size(), 0) {
    neutral_.fill(Eigen::Vector3d::UnitX());
    local_.fill(Eigen::Matrix3d::Identity());
    reset();
}

void HnBuilder::calibrate_neutral(const MarkerTake& calibrated, std::size_t begin, std::size_t end) {
    neutral_.fill(Eigen::Vector3d::UnitX());
    std::array<Eigen::Vector3d, kHnElementCount> sum;
    sum.fill(Eigen::Vector3d::Zero());
    HnFrame frame;
    const std::size_t stride = calibrated.marker_count() * 3;
    for (std::size_t f = begin; f < std::min(end, calibrated.frame_count()); ++f) {
        step(calibrated.positions().data() + f * stride, frame);
        for (std::size_t e = 0; e < kHnElementCount; ++e)
            if (set_->rules[e].neutral && frame.is_valid(HnElement(e)))
                sum[e] += local_[e].transpose() * Eigen::Vector3d::UnitX();
    }
    for (std::size_t e = 0; e < kHnElementCount; ++e)
        if (sum[e].norm() > 1e-9) neutral_[e] = sum[e].normalized();
    reset();
}

double HnBuilder::neutral_offset_deg(HnElement e) const {
    return std::acos(std::clamp(neutral_[std::size_t(e)].x(), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

void HnBuilder::reset() {
    has_last_[0] = has_last_[1] = false;
    last_normal_[0] = last_normal_[1] = Eigen::Vector3d::Zero();
}

// Thesis eq. 3.1: N = V0 x V1, V0 = unit(p0 - p1), V1 = unit(p0 - p2). |V0 x V1| = sin of the angle
// between the upper arm and the shoulder-wrist line: near 0 the plane is undefined. The reference
// there is the previous normal made perpendicular to the upper arm, or, with no history, the normal
// of an elbow bending forward, unit(forward x V0), forward = chest normal (or waist, or +x).
Eigen::Vector3d HnBuilder::arm_normal(const Eigen::Vector3d& shoulder, const Eigen::Vector3d& elbow,
                                      const Eigen::Vector3d& wrist, const HnFrame& frame, int side, bool& held) {
    Eigen::Vector3d v0 = Eigen::Vector3d::Zero(), v1 = Eigen::Vector3d::Zero();
    held = false;
    if (!unit(shoulder - elbow, v0)) return Eigen::Vector3d::Zero();
    if (!unit(shoulder - wrist, v1)) v1 = v0;
    const Eigen::Vector3d n = v0.cross(v1);
    const double s = n.norm();

    Eigen::Vector3d reference = Eigen::Vector3d::UnitY();
    bool have_reference = has_last_[side] && unit(last_normal_[side] - last_normal_[side].dot(v0) * v0, reference);
    if (!have_reference) {
        Eigen::Vector3d forward(1, 0, 0);
        if (frame.is_valid(HnElement::chest_normal)) forward = frame[HnElement::chest_normal];
        else if (frame.is_valid(HnElement::waist_forward)) forward = frame[HnElement::waist_forward];
        have_reference = unit(forward.cross(v0), reference) || unit(Eigen::Vector3d(0, 0, 1).cross(v0), reference) ||
                         unit(Eigen::Vector3d(0, 1, 0).cross(v0), reference);
    }
    // An elbow bends one way only, so the true normal never reverses; a measured reversal is the
    // arm passing through straight under marker noise. Keep the sign of the reference, which keeps
    // the wrist target rotation (eq. 4.14) from turning half a turn about the forearm.
    const Eigen::Vector3d measured = s > 0 ? Eigen::Vector3d((n / s) * (n.dot(reference) < 0 ? -1.0 : 1.0))
                                           : reference;
    Eigen::Vector3d result = Eigen::Vector3d::UnitY();
    if (s >= bent_sin_) {
        result = measured;
    } else if (s <= straight_sin_) {
        result = reference;
        held = true;
    } else {
        const double w = smoothstep((s - straight_sin_) / (bent_sin_ - straight_sin_));
        if (!unit(w * measured + (1.0 - w) * reference, result)) result = reference;
        held = w < 0.5;
    }
    last_normal_[side] = result;
    has_last_[side] = true;
    return result;
}

// The element's local frame [d, l, d x l] (d its marker direction, l the lateral axis made
// orthogonal to d) maps the calibrated local forward vector to this frame's direction.
bool HnBuilder::apply_neutral(std::size_t e, const Eigen::Vector3d& d, const Eigen::Vector3d& lateral,
                              Eigen::Vector3d& out) {
    Eigen::Vector3d l;
    if (!unit(lateral - lateral.dot(d) * d, l)) return false;
    local_[e].col(0) = d;
    local_[e].col(1) = l;
    local_[e].col(2) = d.cross(l);
    out = local_[e] * neutral_[e];
    return true;
}

void HnBuilder::step(const double* frame_positions, HnFrame& out) {
    for (std::size_t l = 0; l < landmark_.size(); ++l)
        seen_[l] = landmark_position(frame_positions, set_->landmark_markers[l], landmark_[l]) ? 1 : 0;
    out.valid = 0;
    out.held = 0;

    for (std::size_t e = 0; e < kHnElementCount; ++e) {
        const auto& rule = set_->rules[e];
        const HnElement element = HnElement(e);
        bool ok = true;
        for (int li : rule.landmark)
            if (li >= 0 && !seen_[std::size_t(li)]) ok = false;
        Eigen::Vector3d value = Eigen::Vector3d::Zero();
        auto L = [&](int k) -> const Eigen::Vector3d& { return landmark_[std::size_t(rule.landmark[std::size_t(k)])]; };
        if (ok) {
            switch (rule.kind) {
                case HnRuleKind::position: value = L(0); break;
                case HnRuleKind::ground_position: value = Eigen::Vector3d(L(0).x(), L(0).y(), 0.0); break;
                case HnRuleKind::direction: {
                    Eigen::Vector3d d = L(1) - L(0), o = Eigen::Vector3d::Zero();
                    if (rule.orthogonal && unit(L(3) - L(2), o)) d -= d.dot(o) * o;
                    ok = unit(d, value);
                    if (ok && rule.neutral) ok = apply_neutral(e, value, o, value);
                    if (ok && rule.ground) {
                        value.z() = 0.0;
                        ok = unit(value, value);
                    }
                    break;
                }
                case HnRuleKind::cross: {
                    ok = unit((L(1) - L(0)).cross(L(3) - L(2)), value);
                    Eigen::Vector3d lateral = Eigen::Vector3d::Zero();
                    if (ok && rule.neutral) ok = unit(L(1) - L(0), lateral) && apply_neutral(e, value, lateral, value);
                    break;
                }
                case HnRuleKind::arm_normal: {
                    const int side = element == HnElement::left_arm_normal ? 0 : 1;
                    bool held = false;
                    ok = unit(arm_normal(L(0), L(1), L(2), out, side, held), value);
                    out.set_held(element, ok && held);
                    break;
                }
            }
        }
        out[element] = ok ? value : Eigen::Vector3d::Zero();
        out.set_valid(element, ok);
    }
}

std::vector<HnFrame> compute_hn(const MarkerTake& calibrated, const ResolvedMarkerSet& set, const HnOptions& options,
                                std::size_t stand_begin, std::size_t stand_end, std::vector<std::string>* notes) {
    HnBuilder builder(set, options);
    if (options.neutral_calibration && stand_end > stand_begin) {
        builder.calibrate_neutral(calibrated, stand_begin, stand_end);
        for (std::size_t e = 0; notes && e < kHnElementCount; ++e) {
            if (!set.rules[e].neutral) continue;
            char buf[160];
            std::snprintf(buf, sizeof buf, "%s: marker direction %.1f deg from forward at the standing posture, removed",
                          std::string(hn_element_name(HnElement(e))).c_str(), builder.neutral_offset_deg(HnElement(e)));
            notes->push_back(buf);
        }
    }
    std::vector<HnFrame> frames(calibrated.frame_count());
    const std::size_t stride = calibrated.marker_count() * 3;
    for (std::size_t f = 0; f < frames.size(); ++f) builder.step(calibrated.positions().data() + f * stride, frames[f]);
    return frames;
}

}  // namespace mimic::hn
