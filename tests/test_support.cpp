#include "test_support.hpp"

#include <algorithm>
#include <cctype>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <sys/wait.h>

namespace mimic::test {

std::string data_dir() {
    if (const char* env = std::getenv("MIMIC_DATA_DIR"); env && *env) return env;
    return MIMIC_DATA_DIR;
}

std::string data_file(const std::string& relative) {
    std::string p = data_dir() + "/" + relative;
    return std::filesystem::exists(p) ? p : std::string();
}

std::string source_dir() { return MIMIC_SOURCE_DIR; }
std::string cli_path() { return MIMIC_CLI_PATH; }

std::string debian_bvh(const std::string& name) {
    std::string p = "/usr/share/assimp/models/BVH/" + name;
    return std::filesystem::exists(p) ? p : std::string();
}

std::string temp_dir(const std::string& tag) {
    std::random_device rd;
    auto dir = std::filesystem::temp_directory_path() /
               ("mimic-test-" + tag + "-" + std::to_string(rd()));
    std::filesystem::create_directories(dir);
    return dir.string();
}

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string quoted(const std::string& text) { return "'" + text + "'"; }

std::string test_name_of_file(const std::string& path) {
    std::string name = std::filesystem::path(path).stem().string();
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
}

std::vector<std::string> folder_entries(const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

int run_command(const std::string& command, std::string* output) {
    std::string cmd = command + " 2>&1";
    FILE* pipe = ::popen(cmd.c_str(), "r");
    if (!pipe) return -1;
    std::array<char, 4096> buf{};
    std::string out;
    while (std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
    int status = ::pclose(pipe);
    if (output) *output = out;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace mimic::test
