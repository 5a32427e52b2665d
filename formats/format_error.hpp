// FormatError: the one exception type every reader and writer throws. Its message is a single
// line that starts with the file and names the problem, e.g.
//   "take.c3d: parameter section points past the end of the file (block 2 of 1)".
#pragma once

#include <stdexcept>
#include <string>

namespace mimic {

class FormatError : public std::runtime_error {
public:
    FormatError(const std::string& file, const std::string& problem)
        : std::runtime_error(file + ": " + problem), file_(file), problem_(problem) {}
    const std::string& file() const { return file_; }
    const std::string& problem() const { return problem_; }

private:
    std::string file_;
    std::string problem_;
};

}  // namespace mimic
