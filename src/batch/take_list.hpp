// The takes of a batch: the inputs given on the command line (files, or folders searched
// recursively for the files the job accepts), sorted and deduplicated, each with the name of its
// output folder. The list, and so every take's index and name, depends only on the inputs, never
// on --jobs or --shard: every shard of a cluster job computes the same list and picks its part.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace mimic::batch {

struct Take {
    std::size_t index = 0;  // position in the whole sorted list (shard k owns index % N == k)
    std::string input;      // path as given, or as found under a given folder
    std::string name;       // output folder name under the batch's output folder
};

// Files named directly are taken whatever their extension (the job then accepts or refuses
// them, as a failed row); folders contribute the files `accepts` takes, recursively, skipping
// `exclude` (the batch's own output folder when it lies inside an input folder). Sorted by
// absolute normalized path; a file reached twice (named and inside a folder) counts once.
// Throws std::invalid_argument when an input does not exist.
std::vector<Take> collect_takes(const std::vector<std::string>& inputs,
                                const std::function<bool(const std::filesystem::path&)>& accepts,
                                const std::filesystem::path& exclude = {});

// Output folder names for sorted absolute paths: the file's stem; inputs that share a stem are
// told apart by their parent folders ("walk/s01/take.c3d" -> "s01_take", adding folders until
// they differ), then by extension ("take_c3d", "take_trc"); anything still equal, or a name the
// batch reserves ("summary..."), gets "-2", "-3"... in list order.
std::vector<std::string> output_names(const std::vector<std::filesystem::path>& sorted_files);

}  // namespace mimic::batch
