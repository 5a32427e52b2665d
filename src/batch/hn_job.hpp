// The human side as a batch job (`mimic batch --do hn`): each marker take (C3D, TRC) becomes a
// folder with hn.csv and hn.json, exactly what `mimic hn` writes, scaled to a robot's height
// when one is given. Summary columns: marker_set, marker_set_match, performer_height_m, scale.
#pragma once

#include <string>

#include "src/batch/batch_job.hpp"
#include "src/hn/hn_take.hpp"

namespace mimic::batch {

// `options` is copied into the job and shared read-only by the worker threads.
BatchJob make_hn_job(const hn::HumanOptions& options);

// The height to scale to for --robot R: a built-in robot's name (hrp2, g1, h1) or a robot map
// file (its "height"). Throws FormatError when R is neither.
double robot_height_for_hn(const std::string& robot);

}  // namespace mimic::batch
