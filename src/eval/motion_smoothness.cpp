#include "src/eval/motion_smoothness.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mimic::eval {

namespace {

constexpr double kJointFloorFraction = 0.05;   // of the velocity limit
constexpr double kJointFloorDefault = 0.2;     // rad/s, joints without a velocity limit
constexpr double kPointFloor = 0.05;           // m/s
constexpr double kChatterCosine = -0.3;
constexpr double kChatterSpeed = 0.5;          // rad/s, norm over the joints

double p95(std::vector<double>& values) {
    if (values.empty()) return 0.0;
    const auto k = static_cast<std::ptrdiff_t>(std::floor(0.95 * double(values.size() - 1)));
    std::nth_element(values.begin(), values.begin() + k, values.end());
    return values[std::size_t(k)];
}

double stream_reversals_per_s(const Eigen::MatrixXd& points, double dt, double duration) {
    if (duration <= 0.0) return 0.0;
    int total = 0;
    for (Eigen::Index r = 0; r < points.rows(); ++r) total += count_reversals(points.row(r), dt, kPointFloor);
    return total / duration;
}

}  // namespace

int count_reversals(const Eigen::Ref<const Eigen::RowVectorXd>& x, double dt, double min_speed) {
    const double floor_step = min_speed * dt;
    int reversals = 0;
    for (Eigen::Index i = 1; i + 1 < x.size(); ++i) {
        const double before = x[i] - x[i - 1], after = x[i + 1] - x[i];
        if (before * after < 0.0 && std::abs(before) > floor_step && std::abs(after) > floor_step) ++reversals;
    }
    return reversals;
}

MotionSmoothness measure_smoothness(const Eigen::MatrixXd& joints, const Eigen::VectorXd& v_max, double dt,
                                    const Eigen::MatrixXd& target_points, const Eigen::MatrixXd& achieved_points) {
    if (!(dt > 0.0)) throw std::invalid_argument("measure_smoothness: dt must be positive");
    if (v_max.size() != joints.rows())
        throw std::invalid_argument("measure_smoothness: one velocity limit per joint row is needed");
    if (target_points.rows() != achieved_points.rows() || target_points.cols() != achieved_points.cols())
        throw std::invalid_argument("measure_smoothness: target and achieved points differ in shape");
    MotionSmoothness out;
    const Eigen::Index n = joints.cols();
    out.duration_s = double(n) * dt;
    std::vector<double> all_accelerations;
    all_accelerations.reserve(std::size_t(std::max<Eigen::Index>(n - 2, 0) * joints.rows()));
    std::vector<double> accelerations;
    int reversals = 0;
    for (Eigen::Index j = 0; j < joints.rows(); ++j) {
        JointSmoothness js;
        js.joint = int(j);
        const double limit = v_max[j];
        const double floor = limit > 0.0 && std::isfinite(limit) ? kJointFloorFraction * limit : kJointFloorDefault;
        js.reversals = count_reversals(joints.row(j), dt, floor);
        reversals += js.reversals;
        accelerations.clear();
        for (Eigen::Index i = 1; i + 1 < n; ++i) {
            const double a = std::abs(joints(j, i + 1) - 2.0 * joints(j, i) + joints(j, i - 1)) / (dt * dt);
            accelerations.push_back(a);
            all_accelerations.push_back(a);
            js.acceleration_max = std::max(js.acceleration_max, a);
        }
        js.acceleration_p95 = p95(accelerations);
        out.joints.push_back(js);
    }
    std::stable_sort(out.joints.begin(), out.joints.end(),
                     [](const JointSmoothness& a, const JointSmoothness& b) { return a.reversals > b.reversals; });
    if (joints.rows() > 0 && out.duration_s > 0.0) out.joint_reversals_per_s = reversals / double(joints.rows()) / out.duration_s;
    out.acceleration_p95 = p95(all_accelerations);
    const double chatter_step = kChatterSpeed * dt;
    for (Eigen::Index i = 1; i + 1 < n; ++i) {
        const auto before = joints.col(i) - joints.col(i - 1);
        const auto after = joints.col(i + 1) - joints.col(i);
        const double nb = before.norm(), na = after.norm();
        if (nb > chatter_step && na > chatter_step && before.dot(after) < kChatterCosine * nb * na) ++out.chatter_frames;
    }
    out.target_reversals_per_s = stream_reversals_per_s(target_points, dt, out.duration_s);
    out.achieved_reversals_per_s = stream_reversals_per_s(achieved_points, dt, out.duration_s);
    return out;
}

std::string describe_smoothness(const MotionSmoothness& s) {
    char line[320];
    std::string most;
    if (!s.joints.empty() && s.joints.front().reversals > 0 && s.duration_s > 0.0) {
        std::snprintf(line, sizeof line, " (most: %s %.1f)", s.joints.front().name.c_str(),
                      s.joints.front().reversals / s.duration_s);
        most = line;
    }
    std::snprintf(line, sizeof line,
                  "joints reverse at speed %.1f times a second each%s; tracked points %.1f reversals/s, their "
                  "targets %.1f; chatter on %d frames; joint accelerations %.0f rad/s^2 at the 95th percentile",
                  s.joint_reversals_per_s, most.c_str(), s.achieved_reversals_per_s, s.target_reversals_per_s,
                  s.chatter_frames, s.acceleration_p95);
    return line;
}

}  // namespace mimic::eval
