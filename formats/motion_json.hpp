// The description of a motion file (motion.json beside motion.csv): robot, rate, frame count,
// joint names in column order, the CSV's column layout, and provenance (input take, robot files,
// stack, options, mimic version) so a colleague can redo the result from the folder alone.
// Written atomically.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "formats/robot_motion.hpp"

namespace mimic {

void write_motion_json(const RobotMotion& motion, const nlohmann::json& provenance, const std::string& path);

}  // namespace mimic
