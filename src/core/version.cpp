#include "version.hpp"
namespace mimic {
const char* version() { return "0.1.0"; }
}  // namespace mimic
