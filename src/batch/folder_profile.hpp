// A lab's own marker-set profile beside its takes: a batch over folders of different labs or
// subjects finds each take's profile in the take's own folder, so no single --markerset has to
// fit them all.
#pragma once

#include <string>

#include "src/hn/hn_take.hpp"

namespace mimic::batch {

// The profile file name looked for beside a take: "markerset.json", or for the subject of
// `options.subject` "markerset.NAME.json" first.
inline constexpr const char* kFolderProfile = "markerset.json";

// `options` for the take `input`: unchanged when they name a marker set or carry a profile;
// otherwise with marker_set set to the profile found beside the take, if any.
hn::HumanOptions options_for_take(const hn::HumanOptions& options, const std::string& input);

}  // namespace mimic::batch
