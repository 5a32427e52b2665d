// The HN model per frame (thesis chapter 3, eq. 3.1-3.2 and 5.7): a causal step from one frame of
// calibrated marker positions (floor frame, scaled) to an HnFrame. The only state is the last arm
// normals, which keep the normal of a straight arm continuous instead of flipping or becoming NaN.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "formats/marker_take.hpp"
#include "src/hn/hn_frame.hpp"
#include "src/hn/marker_set.hpp"

namespace mimic::hn {

struct HnOptions {
    // An arm whose shoulder-elbow and shoulder-wrist directions are closer than straight_arm_deg is
    // "straight": its plane is undefined (thesis 3.1) and the normal is held from the previous frame
    // (projected to stay perpendicular to the arm). Between straight_arm_deg and bent_arm_deg the
    // measured and held normals are blended, so the result stays continuous.
    double straight_arm_deg = 3.0;
    double bent_arm_deg = 10.0;
    // Remove the offsets of the "neutral" directions (head, chest, waist) measured at the standing
    // posture (see HnRule::neutral). Off: the raw marker directions.
    bool neutral_calibration = true;
};

class HnBuilder {
public:
    explicit HnBuilder(const ResolvedMarkerSet& set, const HnOptions& options = {});

    // Forget the held arm normals (start of a new take).
    void reset();
    // One frame: `frame_positions` points at marker_count * 3 doubles (x y z per marker, NaN missing),
    // in the floor frame. No allocation.
    void step(const double* frame_positions, HnFrame& out);

    // Measures, over frames [begin, end) of the calibrated take (the standing posture), the forward
    // direction +x in the local frame of every "neutral" element, so that step() maps it back:
    // V = [d, l, d x l] * local, d the marker direction, l its lateral axis. Resets the arm state.
    void calibrate_neutral(const MarkerTake& calibrated, std::size_t begin, std::size_t end);
    // Angle in degrees between the raw marker direction and the calibrated one, per element.
    double neutral_offset_deg(HnElement e) const;
    const ResolvedMarkerSet& marker_set() const { return *set_; }

private:
    Eigen::Vector3d arm_normal(const Eigen::Vector3d& shoulder, const Eigen::Vector3d& elbow,
                               const Eigen::Vector3d& wrist, const HnFrame& frame, int side, bool& held);
    bool apply_neutral(std::size_t e, const Eigen::Vector3d& d, const Eigen::Vector3d& lateral, Eigen::Vector3d& out);

    const ResolvedMarkerSet* set_;
    double straight_sin_;
    double bent_sin_;
    std::vector<Eigen::Vector3d> landmark_;   // per landmark, this frame
    std::vector<unsigned char> seen_;
    std::array<Eigen::Vector3d, kHnElementCount> neutral_;  // local coordinates of forward
    std::array<Eigen::Matrix3d, kHnElementCount> local_;    // this frame's [d, l, d x l]
    Eigen::Vector3d last_normal_[2];
    bool has_last_[2] = {false, false};
};

// The HN model of a whole calibrated take, one HnFrame per frame.
// With `stand_end > stand_begin` and options.neutral_calibration, the neutral directions are
// calibrated on those frames first.
std::vector<HnFrame> compute_hn(const MarkerTake& calibrated, const ResolvedMarkerSet& set,
                                const HnOptions& options = {}, std::size_t stand_begin = 0,
                                std::size_t stand_end = 0, std::vector<std::string>* notes = nullptr);

}  // namespace mimic::hn
