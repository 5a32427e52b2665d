// Takes of several performers: a C3D whose labels carry one "Name:" prefix per subject
// ("Anna:LFHD", "Ben:LFHD"). The reader strips a prefix that every label shares (the take's
// `subject`); with several, the labels keep theirs and a command picks one subject (--subject).
#pragma once

#include <string>
#include <vector>

#include "formats/marker_take.hpp"

namespace mimic::hn {

// The subjects whose prefixes the labels carry, in order of first appearance; the reader's single
// subject (take.subject) when it stripped one; empty when the labels carry none.
std::vector<std::string> take_subjects(const MarkerTake& take);

// The take of subject `name`: its markers only, prefix removed, `subject` set. An empty name keeps
// a take of at most one subject as it is; a take of several is then refused, naming them. Throws
// FormatError(file, ...) for a name the take does not hold.
MarkerTake select_subject(MarkerTake take, const std::string& name);

}  // namespace mimic::hn
