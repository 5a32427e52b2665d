// RobotMotion as CSV (DESIGN.md): a header line
//   time,base_x,base_y,base_z,base_qw,base_qx,base_qy,base_qz,<joint names...>
// then one line per frame, numbers with 9 significant digits ('.' decimal point, any locale).
// Written atomically. The reader (for tests and tools) refuses anything else with a FormatError
// "FILE: line N: problem".
#pragma once

#include <string>
#include <string_view>

#include "formats/robot_motion.hpp"

namespace mimic {

// FormatError when a value is not finite (a motion file never holds a NaN).
void write_motion_csv(const RobotMotion& motion, const std::string& path);
RobotMotion read_motion_csv(const std::string& path);
// The text of a motion CSV; `path` names it in messages.
RobotMotion parse_motion_csv(std::string_view text, const std::string& path);

}  // namespace mimic
