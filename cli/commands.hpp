// Each subcommand lives in its own file and registers itself on the app; main.cpp only wires
// them and turns errors into exit status 2 with a one-line message.
#pragma once

#include <string>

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
void add_markerset_command(CLI::App& app);

// --markerset's help, the same on every command that reads markers: where a lab's own profile's
// format is described.
inline const std::string kMarkerSetHelp =
    "built-in name (cmu41, plug_in_gait, opensim_tutorial) or a profile JSON file (format: docs/hn-model.md, "
    "\"Marker-set profiles\"; samples/markersets/cmu41.json is one; 'mimic markerset guess TAKE -o FILE' writes "
    "one from a take's labels)";

// --subject's help, the same on every command that reads markers.
inline const std::string kSubjectHelp =
    "the subject to use in a take of several (labels prefixed NAME:, as Vicon writes them; mimic inspect lists "
    "them)";

// Thrown by a command that finished but must exit with a status other than 0 (batch: 3 when some
// takes failed); main returns `status` without printing anything.
struct ExitStatus {
    int status;
};

}  // namespace mimic::cli
