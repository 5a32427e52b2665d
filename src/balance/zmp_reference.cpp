#include "src/balance/zmp_reference.hpp"

#include <algorithm>
#include <cmath>

#include "src/balance/swing_foot.hpp"

namespace mimic::balance {

Eigen::Vector2d sole_center(const Footprint& f, const SoleRectangle& sole) {
    const double c = std::cos(f.robot.z()), s = std::sin(f.robot.z());
    return f.robot.head<2>() + Eigen::Vector2d(c * sole.center.x() - s * sole.center.y(),
                                               s * sole.center.x() + c * sole.center.y());
}

void footprint_per_frame(const std::vector<Footprint>& footprints, std::size_t n, std::vector<int>& left,
                         std::vector<int>& right) {
    left.assign(n, -1), right.assign(n, -1);
    for (std::size_t k = 0; k < footprints.size(); ++k) {
        const Footprint& f = footprints[k];
        std::vector<int>& side = f.foot == Foot::left ? left : right;
        for (std::size_t i = f.begin_frame; i < std::min(n, f.end_frame); ++i) side[i] = int(k);
    }
}

namespace {

// Minimum-jerk move of out[i] from `from` (at frame i0) to `to` (at frame i1), frames i0+1 .. i1
// that lie in [lo, hi).
void move(std::vector<Eigen::Vector2d>& out, long i0, long i1, const Eigen::Vector2d& from, const Eigen::Vector2d& to,
          long lo, long hi) {
    for (long i = std::max(lo, i0 + 1); i < std::min(hi, i1 + 1); ++i)
        out[std::size_t(i)] = from + (to - from) * minimum_jerk(double(i - i0) / double(i1 - i0));
}

}  // namespace

std::vector<Eigen::Vector2d> zmp_reference(const StancePhases& phases, const std::vector<Footprint>& footprints,
                                           const SoleRectangle& sole, const ZmpReferenceOptions& options) {
    const std::size_t n = phases.phase.size();
    std::vector<Eigen::Vector2d> out(n, Eigen::Vector2d::Zero());
    if (n == 0 || footprints.empty()) return out;
    std::vector<int> lp, rp;
    footprint_per_frame(footprints, n, lp, rp);
    const auto centre = [&](int k) { return sole_center(footprints[std::size_t(k)], sole); };
    const long transfer = std::max(1L, std::lround(options.transfer_s * phases.rate_hz));
    for (std::size_t a = 0; a < n;) {
        std::size_t b = a;
        while (b < n && phases.phase[b] == phases.phase[a]) ++b;
        const SupportPhase p = phases.phase[a];
        if (p == SupportPhase::left_support || p == SupportPhase::right_support) {
            const int k = p == SupportPhase::left_support ? lp[a] : rp[a];
            for (std::size_t i = a; i < b; ++i) out[i] = k >= 0 ? centre(k) : (a > 0 ? out[a - 1] : out[i]);
        } else if (lp[a] >= 0 && rp[a] >= 0) {
            const Eigen::Vector2d middle = 0.5 * (centre(lp[a]) + centre(rp[a]));
            const Eigen::Vector2d prev = a > 0 ? out[a - 1] : middle;
            const bool last = b == n;
            // The foot still down when the double support ends carries the robot next.
            Eigen::Vector2d next = middle;
            if (!last) next = phases.phase[b] == SupportPhase::left_support ? centre(lp[a]) : centre(rp[a]);
            const double duration = double(b - a) / phases.rate_hz;
            const long la = long(a), lb = long(b);
            if (!last && a > 0 && duration < options.long_double_support_s) {
                move(out, la - 1, lb, prev, next, la, lb);
            } else {
                const long m = std::max(1L, std::min(transfer, (lb - la) / 2));
                for (std::size_t i = a; i < b; ++i) out[i] = middle;
                if (a > 0) move(out, la - 1, la - 1 + m, prev, middle, la, lb);
                if (!last) move(out, lb - m, lb, middle, next, la, lb);
            }
        } else {
            for (std::size_t i = a; i < b; ++i) out[i] = a > 0 ? out[a - 1] : Eigen::Vector2d::Zero();
        }
        a = b;
    }
    return out;
}

}  // namespace mimic::balance
