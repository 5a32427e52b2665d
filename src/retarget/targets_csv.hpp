// targets.csv of a retargeting: the stack's targets per frame (the scaled HN mapped onto the robot,
// floor frame): time, stance, com_x, com_y, head_x..z, <wrist>_x..z and _qw.._qz (the link's target
// rotation), chest/waist/head direction x..z. Written atomically; FormatError on a non-finite value.
#pragma once

#include <string>
#include <vector>

#include "src/retarget/frame_targets.hpp"

namespace mimic::retarget {

void write_targets_csv(const std::vector<FrameTargets>& targets, double rate_hz, const std::string& path);

}  // namespace mimic::retarget
