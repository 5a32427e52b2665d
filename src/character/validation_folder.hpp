// What `mimic validate-character` writes into its folder, for the output-folder rule
// (formats/output_folder.hpp): an earlier validation is replaced, anything else is the user's.
#pragma once

#include "formats/output_folder.hpp"

namespace mimic::character {

// Recognised by validation.json with its "thesis" and "runs" (what validate_character writes);
// the folder's entries: markers.trc, validation.json, validation.md and the run folders.
const OutputFolderKind& validation_output_kind();

}  // namespace mimic::character
