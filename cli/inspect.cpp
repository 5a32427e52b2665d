// mimic inspect FILE [--json]: what a capture file holds (format, rate, frames, markers and their
// gaps, computed points; for a skeleton take its joint tree).
#include <iostream>
#include <string>

#include "cli/commands.hpp"
#include "formats/format_error.hpp"

namespace mimic::cli {

void add_inspect_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("inspect", "Describe a capture file (C3D, TRC, BVH, FBX)");
    auto file = std::make_shared<std::string>();
    auto json = std::make_shared<bool>(false);
    cmd->add_option("FILE", *file, "capture file")->required();
    cmd->add_flag("--json", *json, "print JSON instead of text");
    cmd->callback([file, json] {
        throw FormatError(*file, "inspect is not implemented yet");
    });
}

}  // namespace mimic::cli
