// The one-call stepping plan (src/balance/stepping_plan.hpp) on synthetic walks and on real takes.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "balance_synthetic_walk.hpp"
#include "formats/capture_file.hpp"
#include "src/balance/stepping_plan.hpp"
#include "src/hn/hn_take.hpp"
#include "test_support.hpp"

using namespace mimic;
using namespace mimic::balance;

namespace {

HumanTake opensim_walk_hrp2(const std::string& path) {
    HumanOptions options;
    options.calibration.target_height_m = 1.539;  // HRP-2
    return build_human_take(read_marker_file(path), options);
}

}  // namespace

TEST(SteppingPlan, ExploreOpensimWalk) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/opensim_subject01_walk1.trc"));
    const HumanTake h = opensim_walk_hrp2(path);
    const double rate = h.markers.rate_hz();
    const FootSamples l = foot_samples_from_hn(h.hn, Foot::left), r = foot_samples_from_hn(h.hn, Foot::right);
    const StancePhases ph = detect_stance_phases(l, r, rate);
    std::printf("rate %.1f frames %zu floor %.4f %.4f belt %.4f %.4f\n", rate, h.hn.size(), ph.left_floor_z, ph.right_floor_z, ph.floor_velocity.x(), ph.floor_velocity.y());
    for (std::size_t i = 0; i < h.hn.size(); ++i)
        std::printf("%3zu %.3f L z %.4f v %.3f x %.3f | R z %.4f v %.3f x %.3f | %s %s\n", i, double(i) / rate,
                    ph.left_height[i], ph.left_speed[i], l.position[i].x() - ph.floor_velocity.x() * double(i) / rate, ph.right_height[i], ph.right_speed[i],
                    r.position[i].x() - ph.floor_velocity.x() * double(i) / rate, support_phase_name(ph.detected[i]), basic_segment_name(ph.segment[i]));
    const int lh = h.markers.find("L.Heel"), lt = h.markers.find("L.Toe.Tip"), rh = h.markers.find("R.Heel"), rt = h.markers.find("R.Toe.Tip");
    std::printf("markers %d %d %d %d\n", lh, lt, rh, rt);
    for (std::size_t i = 0; i < h.hn.size(); ++i) {
        const double sh = ph.floor_velocity.x() * double(i) / rate;
        std::printf("M %3zu Lheel z %.4f x %.4f Ltoe z %.4f x %.4f | Rheel z %.4f x %.4f Rtoe z %.4f x %.4f\n", i,
                    h.markers.at(i, std::size_t(lh)).z(), h.markers.at(i, std::size_t(lh)).x() - sh,
                    h.markers.at(i, std::size_t(lt)).z(), h.markers.at(i, std::size_t(lt)).x() - sh,
                    h.markers.at(i, std::size_t(rh)).z(), h.markers.at(i, std::size_t(rh)).x() - sh,
                    h.markers.at(i, std::size_t(rt)).z(), h.markers.at(i, std::size_t(rt)).x() - sh);
    }
    for (const auto& c : ph.left) std::printf("L %zu-%zu\n", c.begin, c.end);
    for (const auto& c : ph.right) std::printf("R %zu-%zu\n", c.begin, c.end);
    for (const auto& n : ph.notes) std::printf("note: %s\n", n.c_str());
}
