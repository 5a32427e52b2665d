// Each subcommand lives in its own file and registers itself on the app; main.cpp only wires
// them and turns errors into exit status 2 with a one-line message.
#pragma once

#include <CLI/CLI.hpp>

namespace mimic::cli {

void add_inspect_command(CLI::App& app);
void add_hn_command(CLI::App& app);
void add_clean_command(CLI::App& app);
void add_robot_command(CLI::App& app);
void add_synth_markers_command(CLI::App& app);
void add_retarget_command(CLI::App& app);
void add_validate_character_command(CLI::App& app);
void add_batch_command(CLI::App& app);

// Thrown by a command that finished but must exit with a status other than 0 (batch: 3 when some
// takes failed); main returns `status` without printing anything.
struct ExitStatus {
    int status;
};

}  // namespace mimic::cli
