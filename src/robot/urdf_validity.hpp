// The physically invalid values of a parsed URDF, all of them, one message each. urdfdom refuses a
// number it cannot read (nan, inf, 1e999 in an origin, an axis or a limit) but accepts what reads
// as a number and means nothing: a joint range with lower > upper, a zero axis, a negative mass,
// an inertia no body can have. RobotModel refuses a file with any of them (the first named, with
// how many more); `mimic robot inspect` lists them all.
//
// Where the line is drawn:
// - A link without <inertial>, or with mass 0 and a zero inertia, is a frame (a sole, an IMU, a
//   camera) and is fine; so is a joint with lower == upper (a locked joint: "zero-width range" is
//   only suspicious).
// - A link with mass > 0 needs a positive definite inertia whose principal moments satisfy the
//   triangle inequality (I1 + I2 >= I3, within 1e-6 of the trace for rounded CAD figures): the
//   moments of any mass distribution do (I1 + I2 - I3 = 2 * integral of r3^2 dm >= 0), so a
//   matrix that fails it is a typo, not a robot. Every link of hrp2, G1 and H1 passes with a
//   margin of at least 1.2 % of the trace.
// - A massless link may carry a (positive semi-definite) inertia: the dynamics ignore it, so only
//   a negative principal moment is refused there.
// - Negative velocity or effort limits are refused: URDF defines them as magnitudes.
#pragma once

#include <string>
#include <vector>

namespace urdf {
class ModelInterface;
}

namespace mimic::robot {

// "joint 'KNEE': lower limit 2.618 is above the upper limit 0", ... in the order of urdfdom's maps
// (joints, then links, by name). Empty when the model is physically valid.
std::vector<std::string> physical_problems(const urdf::ModelInterface& model);

// Every problem load_urdf_file / load_urdf_string refuse a file for once it parses (what urdfdom
// logged while still returning a model, e.g. an <inertial> it dropped, then physical_problems),
// one message each without the file name; empty when none. Throws FormatError when the file
// cannot be read or urdfdom cannot parse it at all. Defined in robot_model.cpp, beside the parser.
std::vector<std::string> urdf_file_problems(const std::string& path);
std::vector<std::string> urdf_problems(const std::string& xml, const std::string& source);

}  // namespace mimic::robot
