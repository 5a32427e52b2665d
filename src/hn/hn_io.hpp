// HN model files: CSV (time, then <element>_x,_y,_z,<element>_valid per element; empty cells where
// an element is invalid, never NaN) and JSON (rate, element names, per-frame arrays). Written
// atomically.
#pragma once

#include <string>
#include <vector>

#include "src/hn/hn_frame.hpp"

namespace mimic::hn {

void write_hn_csv(const std::vector<HnFrame>& frames, double rate_hz, const std::string& path);
void write_hn_json(const std::vector<HnFrame>& frames, double rate_hz, const std::string& path,
                   const std::vector<std::string>& notes = {});

}  // namespace mimic::hn
