#include "src/balance/footprints.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <locale>
#include <numbers>

#include "formats/atomic_file.hpp"

namespace mimic::balance {

double wrap_angle(double a) {
    a = std::remainder(a, 2.0 * std::numbers::pi);
    return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

namespace {

Eigen::Vector2d rotate(double yaw, const Eigen::Vector2d& v) {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

std::string fmt(const char* format, double a, double b) {
    char buf[160];
    std::snprintf(buf, sizeof buf, format, a, b);
    return buf;
}

std::string fmt(const char* format, double a) {
    char buf[160];
    std::snprintf(buf, sizeof buf, format, a);
    return buf;
}

constexpr double kDeg = 180.0 / std::numbers::pi;

void add_footprints(std::vector<Footprint>& out, Foot foot, const std::vector<ContactInterval>& contacts,
                    const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector2d>& v,
                    const FootprintPlacement& placement, double rate) {
    double last_yaw = 0.0;
    for (const ContactInterval& c : contacts) {
        Eigen::Vector2d mean = Eigen::Vector2d::Zero(), dir = Eigen::Vector2d::Zero();
        for (std::size_t i = c.begin; i < c.end; ++i) {
            mean += p[i].head<2>();
            if (i < v.size() && v[i].allFinite() && v[i].norm() > 1e-9) dir += v[i].normalized();
        }
        mean /= double(std::max<std::size_t>(1, c.end - c.begin));
        const double yaw = dir.norm() > 1e-9 ? std::atan2(dir.y(), dir.x()) : last_yaw;
        last_yaw = yaw;
        Footprint f;
        f.foot = foot, f.begin_frame = c.begin, f.end_frame = c.end;
        f.start_time = double(c.begin) / rate, f.end_time = double(c.end) / rate;
        f.human = Eigen::Vector3d(mean.x(), mean.y(), yaw);
        f.robot = place_footprint(f.human, foot, placement);
        out.push_back(f);
    }
}

}  // namespace

Eigen::Vector3d place_footprint(const Eigen::Vector3d& human, Foot foot, const FootprintPlacement& placement) {
    const Eigen::Vector3d& T = placement.human_to_robot;
    const Eigen::Vector3d& off = foot == Foot::left ? placement.left_offset : placement.right_offset;
    const Eigen::Vector2d p = rotate(T.z(), human.head<2>()) + T.head<2>();
    const double yaw = human.z() + T.z();
    const Eigen::Vector2d q = p + rotate(yaw + off.z(), off.head<2>());
    return {q.x(), q.y(), wrap_angle(yaw + off.z())};
}

FootprintPlacement placement_from_start(const Eigen::Vector3d& hl, const Eigen::Vector3d& hr, const Eigen::Vector3d& rl,
                                        const Eigen::Vector3d& rr) {
    const auto mean_yaw = [](double a, double b) { return std::atan2(std::sin(a) + std::sin(b), std::cos(a) + std::cos(b)); };
    const Eigen::Vector2d mh = 0.5 * (hl.head<2>() + hr.head<2>()), mr = 0.5 * (rl.head<2>() + rr.head<2>());
    const double theta = wrap_angle(mean_yaw(rl.z(), rr.z()) - mean_yaw(hl.z(), hr.z()));
    FootprintPlacement out;
    out.human_to_robot.head<2>() = mr - rotate(theta, mh);
    out.human_to_robot.z() = theta;
    for (int side = 0; side < 2; ++side) {
        const Eigen::Vector3d& h = side == 0 ? hl : hr;
        const Eigen::Vector3d& r = side == 0 ? rl : rr;
        const Eigen::Vector2d p = rotate(theta, h.head<2>()) + out.human_to_robot.head<2>();
        const double yaw = h.z() + theta;
        // The lateral difference in the robot sole's frame; the fore-aft one is dropped.
        const double dy = rotate(-r.z(), r.head<2>() - p).y();
        (side == 0 ? out.left_offset : out.right_offset) = Eigen::Vector3d(0.0, dy, wrap_angle(r.z() - yaw));
    }
    return out;
}

std::vector<Footprint> human_footprints(const StancePhases& phases, const std::vector<Eigen::Vector3d>& left_positions,
                                        const std::vector<Eigen::Vector2d>& left_forward,
                                        const std::vector<Eigen::Vector3d>& right_positions,
                                        const std::vector<Eigen::Vector2d>& right_forward,
                                        const FootprintPlacement& placement) {
    std::vector<Footprint> out;
    add_footprints(out, Foot::left, phases.left, left_positions, left_forward, placement, phases.rate_hz);
    add_footprints(out, Foot::right, phases.right, right_positions, right_forward, placement, phases.rate_hz);
    std::stable_sort(out.begin(), out.end(), [](const Footprint& a, const Footprint& b) {
        return a.begin_frame != b.begin_frame ? a.begin_frame < b.begin_frame : a.foot < b.foot;
    });
    for (std::size_t i = 0; i < out.size(); ++i) out[i].index = i;
    return out;
}

bool soles_overlap(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const SoleRectangle& sole) {
    const Eigen::Vector2d ca = a.head<2>() + rotate(a.z(), sole.center);
    const Eigen::Vector2d cb = b.head<2>() + rotate(b.z(), sole.center);
    const Eigen::Vector2d axes[4] = {rotate(a.z(), Eigen::Vector2d::UnitX()), rotate(a.z(), Eigen::Vector2d::UnitY()),
                                     rotate(b.z(), Eigen::Vector2d::UnitX()), rotate(b.z(), Eigen::Vector2d::UnitY())};
    const double hx = 0.5 * sole.length, hy = 0.5 * sole.width;
    for (const Eigen::Vector2d& u : axes) {
        const double ra = hx * std::abs(u.dot(axes[0])) + hy * std::abs(u.dot(axes[1]));
        const double rb = hx * std::abs(u.dot(axes[2])) + hy * std::abs(u.dot(axes[3]));
        if (std::abs(u.dot(cb - ca)) >= ra + rb - 1e-12) return false;  // a separating axis
    }
    return true;
}

std::size_t make_feasible(std::vector<Footprint>& prints, const FootstepLimits& lim, const SoleRectangle& sole) {
    std::size_t adjusted = 0;
    for (std::size_t k = 0; k < prints.size(); ++k) {
        Footprint& f = prints[k];
        // The support: the other foot's latest footprint that started no later than this one.
        const Footprint* support = nullptr;
        for (std::size_t j = k; j-- > 0;)
            if (prints[j].foot != f.foot) { support = &prints[j]; break; }
        if (!support) continue;
        const double ys = support->robot.z();
        const double side = f.foot == Foot::left ? 1.0 : -1.0;
        Eigen::Vector2d local = rotate(-ys, f.robot.head<2>() - support->robot.head<2>());
        double rel = wrap_angle(f.robot.z() - ys);
        std::string why;
        if (std::abs(rel) > lim.max_yaw_change_rad) {
            why += fmt("yaw change %.1f deg > max %.1f deg: clamped; ", rel * kDeg, lim.max_yaw_change_rad * kDeg);
            rel = std::clamp(rel, -lim.max_yaw_change_rad, lim.max_yaw_change_rad);
        }
        if (local.x() > lim.max_forward_m) {
            why += fmt("step %.3f m forward > max %.3f m: shortened; ", local.x(), lim.max_forward_m);
            local.x() = lim.max_forward_m;
        } else if (local.x() < -lim.max_backward_m) {
            why += fmt("step %.3f m backward > max %.3f m: shortened; ", -local.x(), lim.max_backward_m);
            local.x() = -lim.max_backward_m;
        }
        const double width = side * local.y();
        if (width < lim.min_width_m) {
            why += fmt(width < 0 ? "width %.3f m (crossing) < min %.3f m: pushed apart; "
                                 : "width %.3f m < min %.3f m: pushed apart; ",
                       width, lim.min_width_m);
            local.y() = side * lim.min_width_m;
        } else if (width > lim.max_width_m) {
            why += fmt("width %.3f m > max %.3f m: narrowed; ", width, lim.max_width_m);
            local.y() = side * lim.max_width_m;
        }
        const auto pose = [&] {
            const Eigen::Vector2d p = support->robot.head<2>() + rotate(ys, local);
            return Eigen::Vector3d(p.x(), p.y(), wrap_angle(ys + rel));
        };
        const double before = local.y();
        for (int step = 0; step < 1000 && soles_overlap(pose(), support->robot, sole); ++step) local.y() += side * 0.001;
        if (local.y() != before)
            why += fmt("soles overlapped: pushed out by %.3f m; ", std::abs(local.y() - before));
        if (why.empty()) continue;
        why.resize(why.size() - 2);
        f.robot = pose();
        f.adjusted = why;
        ++adjusted;
    }
    return adjusted;
}

void write_footprints_csv(const std::string& path, const std::vector<Footprint>& prints) {
    write_file_atomically(path, [&](std::ostream& out) {
        out.imbue(std::locale::classic());
        out.precision(9);
        out << "index,foot,start_time,end_time,human_x,human_y,human_yaw,robot_x,robot_y,robot_yaw,adjusted\n";
        for (const Footprint& f : prints) {
            std::string text;
            for (char c : f.adjusted) text += c == '"' ? std::string("\"\"") : std::string(1, c);
            out << f.index << ',' << foot_name(f.foot) << ',' << f.start_time << ',' << f.end_time << ',' << f.human.x()
                << ',' << f.human.y() << ',' << f.human.z() << ',' << f.robot.x() << ',' << f.robot.y() << ','
                << f.robot.z() << ",\"" << text << "\"\n";
        }
    });
}

}  // namespace mimic::balance
