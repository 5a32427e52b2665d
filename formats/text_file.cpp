#include "formats/text_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "formats/format_error.hpp"

namespace mimic {

std::string read_text_file(const std::string& path, const std::string& what_it_is) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw FormatError(path, "is a folder, not a " + what_it_is);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FormatError(path, "cannot open the " + what_it_is + " for reading");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw FormatError(path, "cannot read the " + what_it_is + " (read error)");
    return text.str();
}

}  // namespace mimic
