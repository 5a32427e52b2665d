// The HN model per frame (thesis chapter 3, eq. 3.1-3.2 and 5.7): a causal step from one frame of
// calibrated marker positions (floor frame, scaled) to an HnFrame. The only state is the last arm
// normals, which keep the normal of a straight arm continuous instead of flipping or becoming NaN.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "formats/marker_take.hpp"
#include "src/hn/hn_frame.hpp"
#include "src/hn/marker_set.hpp"

namespace mimic {

struct HnOptions {
    // An arm whose shoulder-elbow and shoulder-wrist directions are closer than straight_arm_deg is
    // "straight": its plane is undefined (thesis 3.1) and the normal is held from the previous frame
    // (projected to stay perpendicular to the arm). Between straight_arm_deg and bent_arm_deg the
    // measured and held normals are blended, so the result stays continuous.
    double straight_arm_deg = 3.0;
    double bent_arm_deg = 10.0;
};

class HnBuilder {
public:
    explicit HnBuilder(const ResolvedMarkerSet& set, const HnOptions& options = {});

    // Forget the held arm normals (start of a new take).
    void reset();
    // One frame: `frame_positions` points at marker_count * 3 doubles (x y z per marker, NaN missing),
    // in the floor frame. No allocation.
    void step(const double* frame_positions, HnFrame& out);

private:
    Eigen::Vector3d arm_normal(const Eigen::Vector3d& shoulder, const Eigen::Vector3d& elbow,
                               const Eigen::Vector3d& wrist, const HnFrame& frame, int side, bool& held);

    const ResolvedMarkerSet* set_;
    double straight_sin_;
    double bent_sin_;
    std::vector<Eigen::Vector3d> landmark_;   // per landmark, this frame
    std::vector<unsigned char> seen_;
    Eigen::Vector3d last_normal_[2];
    bool has_last_[2] = {false, false};
};

// The HN model of a whole calibrated take, one HnFrame per frame.
std::vector<HnFrame> compute_hn(const MarkerTake& calibrated, const ResolvedMarkerSet& set,
                                const HnOptions& options = {});

}  // namespace mimic
