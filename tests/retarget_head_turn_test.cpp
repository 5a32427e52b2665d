// A standing performer who only turns or nods the head, well inside HRP-2's neck range: the robot's
// head must follow within 1 deg (issue 15, item 1: "a synthesized take whose head only turns
// +-30 deg comes out within 1 deg"). The take is the real standing trial (pig_static_trial.c3d)
// tiled forth and back to 12 s, its four head markers turned about a pivot 6 cm below their
// centre. It pins the cause of the trunk's errors: the HN waist vector lies on the floor, and
// compared as a whole vector (the stack's old "orientation_vector" waist) it also asked for a
// level pelvis, one row more than HRP-2's 10 trunk DoF give, so the lowest level, the head's
// direction, paid (2.3 deg RMS on the turn, 4.7 on the nod). As a heading (samples/stacks/
// feet_fixed.json) every level is met.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "formats/capture_file.hpp"
#include "formats/marker_writers.hpp"
#include "src/pipeline/retarget_take.hpp"
#include "tests/test_support.hpp"

namespace {

using namespace mimic;
using namespace mimic::retarget;
using namespace mimic::pipeline;
namespace fs = std::filesystem;

enum class Turn { yaw, pitch };

// The standing trial, `seconds` long (frames played forth and back), the head markers turned by
// amplitude_deg sin(2 pi t / 4 s) about the vertical (yaw) or the head's left-right axis (pitch).
MarkerTake turning_head(const MarkerTake& standing, Turn turn, double amplitude_deg, double seconds) {
    const std::size_t n = std::size_t(seconds * standing.rate_hz());
    MarkerTake take(standing.names(), standing.rate_hz(), n);
    take.provenance = standing.provenance;
    const int head[4] = {standing.find("LFHD"), standing.find("RFHD"), standing.find("LBHD"), standing.find("RBHD")};
    // Frames 0, 1, ..., last, last - 1, ..., 0, 1, ...: a continuous take of any length.
    const std::size_t period = 2 * (standing.frame_count() - 1);
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  // the trial's lab frame is z up
    for (std::size_t f = 0; f < n; ++f) {
        const std::size_t phase = f % period;
        const std::size_t source = phase < standing.frame_count() ? phase : period - phase;
        for (std::size_t m = 0; m < standing.marker_count(); ++m) take.at(f, m) = standing.at(source, m);
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        for (int h : head) centre += standing.at(source, std::size_t(h)) / 4.0;
        const Eigen::Vector3d pivot = centre - 0.06 * up;
        Eigen::Vector3d axis = up;
        if (turn == Turn::pitch) {
            const Eigen::Vector3d lateral = standing.at(source, std::size_t(head[0])) - standing.at(source, std::size_t(head[1]));
            axis = (lateral - lateral.dot(up) * up).normalized();
        }
        const double t = double(f) / standing.rate_hz();
        const double angle = amplitude_deg * std::numbers::pi / 180.0 * std::sin(2.0 * std::numbers::pi * t / 4.0);
        const Eigen::Matrix3d r = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
        for (int h : head) take.at(f, std::size_t(h)) = pivot + r * (standing.at(source, std::size_t(h)) - pivot);
    }
    return take;
}

nlohmann::json retarget_turn(Turn turn, double amplitude_deg, const std::string& stack, const std::string& tag) {
    const std::string trial = test::data_file("mocap/pig_static_trial.c3d");
    const fs::path dir = test::temp_dir("head_turn_" + tag);
    const std::string take = (dir / "take.trc").string();
    write_trc(turning_head(read_marker_file(trial), turn, amplitude_deg, 12.0), take);
    const RobotSetup setup = load_robot_setup("hrp2", "", stack);
    fs::create_directories(dir / "out");
    retarget_take(take, setup, RetargetOptions{}, dir / "out");
    nlohmann::json metrics;
    std::ifstream(dir / "out" / "metrics.json") >> metrics;
    return metrics;
}

// The old stack: the waist as a whole vector (every other level the same).
std::string stack_with_full_waist_vector() {
    const fs::path path = fs::path(test::temp_dir("head_turn_stack")) / "full_waist.json";
    std::string text = test::slurp(test::source_dir() + "/samples/stacks/feet_fixed.json");
    const std::string heading = "{\"type\": \"heading\", \"target\": \"waist\"}";
    const std::size_t at = text.find(heading);
    if (at != std::string::npos) text.replace(at, heading.size(), "{\"type\": \"orientation_vector\", \"target\": \"waist\"}");
    std::ofstream(path) << text;
    return path.string();
}

TEST(RetargetHeadTurn, TurningTheHeadThirtyDegreesComesOutWithinOneDegree) {
    MIMIC_REQUIRE_FILE(trial, test::data_file("mocap/pig_static_trial.c3d"));
    const nlohmann::json metrics = retarget_turn(Turn::yaw, 30.0, "", "yaw");
    const nlohmann::json& rms = metrics["rms"];
    EXPECT_LT(rms["head_orientation_deg"]["total"].get<double>(), 1.0);  // 0.00 measured
    EXPECT_LT(rms["chest_orientation_deg"]["total"].get<double>(), 0.1);
    EXPECT_LT(rms["waist_orientation_deg"]["total"].get<double>(), 0.1);
    EXPECT_LT(rms["head_position_m"]["total"].get<double>(), 1e-4);
    // Every frame's head target is within the neck's range, and counted so.
    EXPECT_EQ(rms["head_orientation_deg"]["in_range"]["frames"].get<int>(), 1440);
    // A slow, reachable turn is followed smoothly: nothing chatters, and the tracked points reverse
    // no more than their targets (src/eval/motion_smoothness.hpp).
    const nlohmann::json& smooth = metrics["smoothness"];
    EXPECT_EQ(smooth["chatter_frames"].get<int>(), 0);
    EXPECT_EQ(smooth["joint_reversals_per_s"].get<double>(), 0.0);
    EXPECT_LE(smooth["achieved_reversals_per_s"].get<double>(), smooth["target_reversals_per_s"].get<double>());
    // 1.79 rad/s^2 measured; the head's own turn asks 0.52 rad x (2 pi / 4 s)^2 = 1.3.
    EXPECT_LT(smooth["acceleration_p95_rad_s2"].get<double>(), 5.0);
}

TEST(RetargetHeadTurn, NoddingTwentyDegreesComesOutWithinOneDegree) {
    MIMIC_REQUIRE_FILE(trial, test::data_file("mocap/pig_static_trial.c3d"));
    const nlohmann::json rms = retarget_turn(Turn::pitch, 20.0, "", "pitch")["rms"];
    EXPECT_LT(rms["head_orientation_deg"]["total"].get<double>(), 1.0);  // 0.00 measured
    EXPECT_LT(rms["head_position_m"]["total"].get<double>(), 1e-4);
}

TEST(RetargetHeadTurn, AWaistComparedAsAWholeVectorCostsTheHeadItsDirection) {
    MIMIC_REQUIRE_FILE(trial, test::data_file("mocap/pig_static_trial.c3d"));
    const std::string stack = stack_with_full_waist_vector();
    const nlohmann::json yaw = retarget_turn(Turn::yaw, 30.0, stack, "yaw_full_waist")["rms"];
    const nlohmann::json pitch = retarget_turn(Turn::pitch, 20.0, stack, "pitch_full_waist")["rms"];
    // 2.31 and 4.66 deg measured: the head's direction is the level that pays for the waist's
    // extra row. Its pitch part carries it (the head yaw itself is followed).
    EXPECT_GT(yaw["head_orientation_deg"]["total"].get<double>(), 1.5);
    EXPECT_GT(pitch["head_orientation_deg"]["total"].get<double>(), 3.0);
    EXPECT_GT(yaw["head_orientation_deg"]["pitch"].get<double>(), yaw["head_orientation_deg"]["yaw"].get<double>());
}

}  // namespace
