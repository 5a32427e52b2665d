// Each subcommand lives in its own file and registers itself on the app; main.cpp only wires
// them and turns errors into exit status 2 with a one-line message.
#pragma once

#include <CLI/CLI.hpp>

namespace mimic::cli {

void add_inspect_command(CLI::App& app);
void add_hn_command(CLI::App& app);
void add_robot_command(CLI::App& app);
void add_synth_markers_command(CLI::App& app);
void add_retarget_command(CLI::App& app);

}  // namespace mimic::cli
