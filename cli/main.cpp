// The `mimic` command. Exit status: 0 success, 1 usage error (CLI11), 2 the input or the
// configuration was refused (the message says which file and why), 3 batch: some takes failed.
#include <cstdio>
#include <exception>
#include <iostream>

#include "cli/commands.hpp"
#include "formats/format_error.hpp"

int main(int argc, char** argv) {
    CLI::App app{"mimic: transfer human motion capture onto humanoid robots"};
    app.set_version_flag("--version", std::string("mimic ") + MIMIC_VERSION);
    app.require_subcommand(1);
    mimic::cli::add_inspect_command(app);
    mimic::cli::add_clean_command(app);
    mimic::cli::add_hn_command(app);
    mimic::cli::add_robot_command(app);
    mimic::cli::add_synth_markers_command(app);
    mimic::cli::add_retarget_command(app);
    mimic::cli::add_validate_character_command(app);
    mimic::cli::add_batch_command(app);
    mimic::cli::add_markerset_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // CLI11's own codes (105 for a value out of range, 106 for a missing argument...) are
        // not ours to promise: any usage error is 1; --help and --version are 0.
        return app.exit(e) == 0 ? 0 : 1;
    } catch (const mimic::cli::ExitStatus& e) {
        return e.status;
    } catch (const std::exception& e) {
        std::cerr << "mimic: error: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
