// Stance of the performer per frame, from the HN feet (thesis 4.4: "the transition of stance ...
// is detected using the position and velocity of the feet. When either of these measures exceed a
// pre-determined threshold a change of stance is said to have occurred").
//
// A foot lifts when its height above its height at the first frame exceeds lift_height_m or its
// horizontal speed exceeds lift_speed_mps; a lifted foot lands again when both fall below the
// lower land_* thresholds (hysteresis, so noise near one threshold does not flicker the stance).
// Both feet down: double support; one lifted: single support on the other; both lifted (a jump):
// the previous stance is kept. Causal, one frame at a time. Units: the HN's (floor frame, scaled
// to the robot), m and m/s.
#pragma once

#include <Eigen/Core>

#include "src/hn/hn_frame.hpp"

namespace mimic::balance {

enum class Stance { double_support, left_support, right_support };

const char* stance_name(Stance s);

struct StanceOptions {
    double lift_height_m = 0.04;
    double lift_speed_mps = 0.40;
    double land_height_m = 0.025;
    double land_speed_mps = 0.20;
};

class StanceDetector {
public:
    explicit StanceDetector(const StanceOptions& options = {}) : options_(options) {}
    // The stance at this frame; dt the time since the previous frame (s). A foot whose element is
    // invalid keeps its state.
    Stance step(const hn::HnFrame& frame, double dt);
    Stance stance() const { return stance_; }

private:
    struct Foot {
        bool seen = false, lifted = false;
        Eigen::Vector3d last = Eigen::Vector3d::Zero();
        double ground_z = 0.0;
    };
    void update_foot(Foot& foot, const Eigen::Vector3d& p, double dt) const;

    StanceOptions options_;
    Foot left_, right_;
    Stance stance_ = Stance::double_support;
};

}  // namespace mimic::balance
