#include "source_paths.hpp"
namespace mimic {
std::string samples_source_dir() { return MIMIC_SAMPLES_DIR; }
}  // namespace mimic
