// report.md of a retargeting: a readable evaluation in the style of the thesis's tables 4.1 and
// 3.3, our RMS beside the thesis's figures (REFERENCE section 10), then limits, balance, reach,
// the solver's effort and speed. Written atomically.
#pragma once

#include <string>

#include "src/eval/retarget_metrics.hpp"

namespace mimic::report {

std::string retarget_report_markdown(const eval::RetargetMetrics& m);
void write_retarget_report(const eval::RetargetMetrics& m, const std::string& path);

}  // namespace mimic::report
