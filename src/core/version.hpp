#pragma once
namespace mimic {
// The library's version, written into every output folder's provenance.
const char* version();
}  // namespace mimic
