// Calibration of a take to the floor frame of the thesis (section 3.1; REFERENCE section 2): find
// the standing interval at the start, detect the up axis (Y-up or Z-up files), fix the floor frame
// from that posture (x forward, z up, feet on the y axis, origin midway between the feet on the
// floor), measure the performer's height and scale positions to the robot's height.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "formats/marker_take.hpp"
#include "src/hn/marker_set.hpp"

namespace mimic::hn {

struct CalibrationOptions {
    double target_height_m = 0.0;      // robot height; 0 keeps the performer's size (scale 1)
    double stand_window_s = 0.5;       // length of the standing interval looked for
    double stand_search_s = 3.0;       // how far into the take to look for it
    double stand_speed_mps = 0.15;     // landmarks slower than this count as standing
};

struct FloorCalibration {
    std::size_t stand_begin = 0;       // standing interval [stand_begin, stand_end) in frames
    std::size_t stand_end = 0;
    bool standing_found = false;       // false: the take does not start still; the least-moving window was used
    bool feet_line_used = false;       // y axis from the feet (standing) or from the foot directions (walking)
    std::string up_axis;               // lab axis that is up: "+z" or "+y"
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // lab -> floor axes (rows: x, y, z of the floor)
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();        // floor origin in lab coordinates (metres)
    double performer_height_m = 0.0;
    double scale = 1.0;                // target height / performer height
    std::vector<std::string> notes;

    Eigen::Vector3d to_floor(const Eigen::Vector3d& lab) const { return scale * (rotation * (lab - origin)); }
};

// Throws FormatError(take file, ...) when no posture in the search window has the landmarks the
// calibration needs (feet, head), or when the performer is not upright (lying down).
FloorCalibration calibrate_floor(const MarkerTake& take, const ResolvedMarkerSet& set,
                                 const CalibrationOptions& options = {});

// Moves every visible sample into the floor frame, scaled. Missing samples stay NaN.
void apply_calibration(const FloorCalibration& calibration, MarkerTake& take);

}  // namespace mimic::hn
