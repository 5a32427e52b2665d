// Offline contact detection of both feet over a whole take, the support phase per frame, flight
// phases bridged so that the robot always keeps a support, and the basic segments of the thesis
// (chapter 5.1.1; REFERENCE section 6). Non-causal: the whole take is known (issue 17, item 1).
//
// A foot is in contact when its height above its own floor level and its horizontal speed are
// both low, with hysteresis (it enters contact below both land_* thresholds and leaves it only
// above either lift_* one; the first frame is judged by the land_* ones) and minimum durations
// (gaps in a contact shorter than min_gap_s are closed first, then contacts shorter than
// min_contact_s are dropped). The thresholds, and why:
//   - enter contact below land_height_m 0.045 and land_speed_mps 0.9, the upper ends of the
//     ranges REFERENCE section 6 quotes (3-6 cm, 0.15-0.9 m/s): our P_lf is the centroid of the
//     heel, toe and ankle markers, not a heel or toe marker. At heel strike the heel is down but
//     the forefoot still rotates down, so the centroid is 4-4.5 cm above its stance level and
//     moves at about 1 m/s; one frame later it is under 0.045 m and 0.9 m/s. Hand marks on the
//     shared OpenSim walk (docs/stepping.md): onsets 1 frame (17 ms) after heel strike with these
//     values, 5 frames (83 ms) with holosoma's 3 cm / 0.3 m/s, which find foot-flat instead.
//   - leave contact above lift_height_m 0.065 or lift_speed_mps 1.3: the centroid rises with the
//     heel long before the toe leaves (heel-off to toe-off takes about 80 ms); the human still
//     stands on the toes, and a flat-soled robot has to keep the whole sole down until then.
//     These put the end within 2 frames (33 ms) of toe-off on the OpenSim walk, where 5 cm and
//     0.6 m/s ended every stance 4-5 frames early. A stance foot neither rises 6.5 cm nor moves at
//     1.3 m/s; the cost is that a shuffling step lower and slower than that is not seen.
//   - min_contact_s 0.10, gaps up to min_gap_s 0.067 closed: holosoma's values (REFERENCE 6).
// The floor level of a foot is the 5th percentile of its height over the take (offline; robust to
// a few low outliers; the foot stands at its floor level for far more than 5% of any take with
// a stance). The speed is the centred difference over +-speed_half_window_s (about 25 ms), which
// averages the marker noise without smearing a lift-off by more than a frame or two.
//
// Treadmills: on a treadmill take (the shared OpenSim walk is one: the pelvis stays put while a
// stance foot moves back with the belt at 1.16 m/s) no foot is ever still in the capture frame.
// The floor's horizontal velocity is estimated as the median velocity of both feet over the
// frames where they are flat on the floor (within 1.5 cm of their floor level); above
// treadmill_min_speed_mps (0.2 m/s: a stance foot overground moves at < 0.1 m/s) the take is taken
// as a treadmill take and every foot position is moved into the belt's frame, p − v t, where a
// stance foot is still and the walker travels as overground. The speed thresholds and all later stages (footprints,
// swing paths) then work in that frame (ground_positions); StancePhases::floor_velocity says what
// was removed, so that the rest of the body can be moved the same way.
//
// Invalid samples (a lost foot marker) hold the last valid sample (the first valid one before
// it); no value is ever NaN. A foot never valid is taken as standing at its (zero) position.
//
// Bridging a flight (neither foot in contact; a jump, a run): the foot that lifted last keeps its
// contact through the flight until the first landing. Why this one and not "the foot that lands
// next": keeping the last support makes the robot stay where it is and let the human's landing
// come to it, so no footprint is moved in time before the human reached it; and the support
// before a flight is the foot that pushed off last, so the ZMP reference stays on a foot the CoM
// was already over. When the same foot lifts last and lands first (a hop) its two stances merge
// (the robot stands instead of hopping; the footprint is the mean of both). When bridging leaves
// the kept foot a swing shorter than min_bridged_swing_s (both feet of a jump land together),
// its landing is delayed until the swing lasts min_bridged_swing_s, as long as its next stance
// keeps min_contact_s and the other foot is down: the robot steps after the jump instead of
// teleporting a foot.
//
// Phases: DSS both feet in contact, LFSS only the left, RFSS only the right, flight none.
// Segments (thesis 5.1.1, on the bridged phases): a segment runs from one change of stance to the
// frame before the next, and is named by the stance it starts in and the one that follows:
// START_LFSS / START_RFSS (from the first frame, double support, to just before the first single
// support), LFSS_TO_DSS, LFSS_TO_RFSS, RFSS_TO_DSS, RFSS_TO_LFSS, DSS_LFSS, DSS_RFSS. The thesis
// does not name the last segment of a take (no next stance) nor a take that never changes stance;
// ours: DSS_END, LFSS_END, RFSS_END and START_END.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/hn/hn_frame.hpp"

namespace mimic::balance {

enum class SupportPhase : std::uint8_t { double_support, left_support, right_support, flight };
enum class BasicSegment : std::uint8_t {
    start_lfss, start_rfss, lfss_to_dss, lfss_to_rfss, rfss_to_dss, rfss_to_lfss, dss_lfss, dss_rfss,
    dss_end, lfss_end, rfss_end, start_end
};
enum class Foot : std::uint8_t { left, right };

// "DSS", "LFSS", "RFSS", "flight".
const char* support_phase_name(SupportPhase p);
// "START_LFSS" ... "DSS_RFSS", "DSS_END", "LFSS_END", "RFSS_END", "START_END".
const char* basic_segment_name(BasicSegment s);
const char* foot_name(Foot f);  // "left", "right"

// One foot over the take, floor frame (x forward, z up; m), one sample per frame.
struct FootSamples {
    std::vector<Eigen::Vector3d> position;
    std::vector<Eigen::Vector2d> forward;  // horizontal forward (need not be unit); zero: unknown
    std::vector<std::uint8_t> valid;       // 1 valid; empty: every sample valid
};

// The HN foot of every frame (P_lf, V_lf or P_rf, V_rf), valid where the position element is.
FootSamples foot_samples_from_hn(const std::vector<hn::HnFrame>& hn, Foot foot);

struct StancePhaseOptions {
    double land_height_m = 0.045;
    double lift_height_m = 0.065;
    double land_speed_mps = 0.9;
    double lift_speed_mps = 1.3;
    double min_contact_s = 0.10;
    double min_gap_s = 0.067;
    double floor_percentile = 0.05;
    double speed_half_window_s = 0.025;
    double min_bridged_swing_s = 0.25;
    bool detect_treadmill = true;          // estimate the floor velocity; false: floor_velocity
    double treadmill_min_speed_mps = 0.2;
    Eigen::Vector2d floor_velocity = Eigen::Vector2d::Zero();  // m/s, used when !detect_treadmill
};

// A contact (stance) of one foot: frames [begin, end).
struct ContactInterval {
    std::size_t begin = 0, end = 0;
};

struct StancePhases {
    double rate_hz = 0.0;
    std::vector<SupportPhase> detected;   // per frame, before bridging (may be flight)
    std::vector<SupportPhase> phase;      // per frame, bridged: never flight
    std::vector<BasicSegment> segment;    // per frame, from `phase`
    std::vector<ContactInterval> left_detected, right_detected;  // before bridging
    std::vector<ContactInterval> left, right;                    // bridged, sorted, disjoint
    std::vector<std::uint8_t> left_contact, right_contact;       // per frame, bridged
    double left_floor_z = 0.0, right_floor_z = 0.0;              // the feet's floor levels
    std::vector<double> left_height, right_height;               // above the floor level, per frame
    std::vector<double> left_speed, right_speed;                 // horizontal, m/s, per frame
    Eigen::Vector2d floor_velocity = Eigen::Vector2d::Zero();   // removed from the feet (treadmill)
    std::size_t flight_frames = 0;                               // frames bridged
    std::vector<std::string> notes;                              // what was bridged or delayed
};

// The held (invalid samples filled) positions of a foot.
std::vector<Eigen::Vector3d> held_positions(const FootSamples& foot, std::size_t frame_count);

// The held positions in the floor's frame, p(t) − v t (t = frame / rate; v = floor_velocity,
// zero overground): what the footprints and swing paths read.
std::vector<Eigen::Vector3d> ground_positions(const FootSamples& foot, std::size_t frame_count, double rate_hz,
                                              const Eigen::Vector2d& floor_velocity);

// The floor's horizontal velocity from the feet (see the treadmill note above): zero when below
// treadmill_min_speed_mps.
Eigen::Vector2d estimate_floor_velocity(const FootSamples& left, const FootSamples& right, double rate_hz,
                                        const StancePhaseOptions& options = {});

// Whole-take detection. Throws std::invalid_argument when the feet's frame counts differ or
// rate_hz <= 0.
StancePhases detect_stance_phases(const FootSamples& left, const FootSamples& right, double rate_hz,
                                  const StancePhaseOptions& options = {});

// The basic segment of every frame of a phase sequence without flight.
std::vector<BasicSegment> basic_segments(const std::vector<SupportPhase>& phase);

// DIR/stances.csv: frame,time,phase,segment (bridged phase).
void write_stances_csv(const std::string& path, const StancePhases& phases);

}  // namespace mimic::balance
