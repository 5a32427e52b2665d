#pragma once
#include <string>
namespace mimic {
// The samples/ folder of the source tree this library was built from (built-in robots, maps).
// Only this function knows the path, so no other object file depends on where the tree lives
// (which keeps compiler caches valid across clones).
std::string samples_source_dir();
}  // namespace mimic
