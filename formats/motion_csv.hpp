// RobotMotion as CSV (DESIGN.md): a header line
//   time,base_x,base_y,base_z,base_qw,base_qx,base_qy,base_qz,<joint names...>
// then one line per frame, numbers with 9 significant digits ('.' decimal point, any locale).
// Written atomically. The reader (for tests and tools) refuses anything else with a FormatError
// "FILE: line N: problem".
#pragma once

#include <string>

#include "formats/robot_motion.hpp"

namespace mimic {

// FormatError when a value is not finite (a motion file never holds a NaN).
void write_motion_csv(const RobotMotion& motion, const std::string& path);
RobotMotion read_motion_csv(const std::string& path);

}  // namespace mimic
