// read_text_file: a whole file into a string, the one way every reader of a text format (TRC,
// motion CSV, URDF, JSON configuration) gets its bytes. Refuses with a FormatError naming the
// file: a folder, a file that cannot be opened (with `what_it_is`, e.g. "URDF file", in the
// message) and a read that fails half-way.
#pragma once

#include <string>

namespace mimic {

std::string read_text_file(const std::string& path, const std::string& what_it_is = "file");

}  // namespace mimic
