// The cleaning stage as a batch job (`mimic batch --do clean`): each marker take (C3D, TRC)
// becomes a folder with cleaned.c3d (the filled samples marked, residual 0; analog and events
// kept) and cleaning.json, what `mimic clean --json` writes. Summary columns: missing_samples,
// filled_by_segment, filled_by_smoother, still_missing.
#pragma once

#include "src/batch/batch_job.hpp"
#include "src/capture/take_cleaning.hpp"

namespace mimic::batch {

// `options` is copied into the job and shared read-only by the worker threads.
BatchJob make_clean_job(const capture::CleaningOptions& options);

}  // namespace mimic::batch
