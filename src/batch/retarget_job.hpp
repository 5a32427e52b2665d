// The main job as a batch job (`mimic batch --do retarget`, the default): each marker take (C3D,
// TRC) becomes a folder with exactly what `mimic retarget` writes. The robot (model, map, stack,
// collision proxies) is loaded once and shared read-only by the worker threads. Summary columns
// are the take's quality figures (never timings: rows must not depend on the machine or --jobs).
#pragma once

#include <memory>

#include "src/batch/batch_job.hpp"
#include "src/pipeline/retarget_take.hpp"

namespace mimic::batch {

BatchJob make_retarget_job(std::shared_ptr<const retarget::RobotSetup> setup, const pipeline::RetargetOptions& options);

}  // namespace mimic::batch
