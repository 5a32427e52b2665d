// The files of samples/ (marker-set profiles, robots, maps, task stacks) compiled into the library,
// so the `mimic` command needs no installed data folder. The build generates the table
// (CMakeLists.txt, "samples/").
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace mimic {

// Text of samples/<relative_path>, or an empty optional-like view when there is none.
// Returns true and fills `text` when the file exists.
bool embedded_sample(std::string_view relative_path, std::string_view& text);

// All embedded paths below a folder, e.g. embedded_samples_in("markersets/").
std::vector<std::string> embedded_samples_in(std::string_view folder);

namespace detail {
struct EmbeddedFile {
    const char* path;
    std::string_view text;
};
extern const EmbeddedFile kEmbeddedFiles[];
extern const std::size_t kEmbeddedFileCount;
}  // namespace detail

}  // namespace mimic
