#include "atomic_file.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "format_error.hpp"
#include "staged_directory.hpp"

namespace mimic {

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
    // Unique per process and call: threads of one batch may write files of the same name.
    const std::string tmp = unique_sibling(path, "tmp").string();
    try {
        {
            std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
            if (!out) throw FormatError(path, "cannot open for writing");
            write(out);
            out.flush();
            if (!out) throw FormatError(path, "write failed (disk full?)");
        }
        std::error_code ec;
        std::filesystem::rename(tmp, path, ec);
        if (ec) throw FormatError(path, "cannot rename temporary file: " + ec.message());
    } catch (...) {
        std::error_code ignored;
        std::filesystem::remove(tmp, ignored);
        throw;
    }
}

}  // namespace mimic
