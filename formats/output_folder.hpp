// The rule of every command that writes an output folder (retarget, validate-character, batch,
// and export when it comes): a user's file is never lost. Before any work the command claims its
// folder: an absent or empty folder is fine; an earlier output of the same command, recognised by
// its own marker file and holding nothing else, may be replaced; anything else (a file the command
// did not write, a folder of another tool) is refused with exit status 2 unless --overwrite is
// given, and the message says so. Each command describes its output with an OutputFolderKind; the
// rule itself lives here only.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace mimic {

struct OutputFolderKind {
    std::string command;  // "mimic retarget": for messages
    std::string marker;   // how an earlier output is recognised, for messages ("motion.json with mimic's provenance")
    std::string overwrite_effect;  // what --overwrite does, for messages (kReplaceWhole for a staged folder)
    // True when `dir` (an existing folder) carries the command's marker.
    std::function<bool(const std::filesystem::path& dir)> recognises;
    // True when the entry `dir/name` is one the command writes (the marker included); any other
    // entry is the user's.
    std::function<bool(const std::filesystem::path& dir, const std::string& name)> writes;
};

// What --overwrite does to a folder written whole (StagedDirectory): the old folder goes.
extern const char* const kReplaceWhole;

struct OutputFolderClaim {
    bool earlier_output = false;  // dir holds the command's earlier output and nothing else
    // What will be replaced, one line for the user ("replacing the earlier mimic retarget output
    // in out/take"); empty when dir is absent or empty.
    std::string note;
};

// Claims `dir` for `kind` before any work. Throws FormatError naming `dir` when it exists and is not a folder, or when
// it holds entries the command did not write and `overwrite` is false; the message names the
// first of them and says that --overwrite would replace them.
OutputFolderClaim claim_output_folder(const std::filesystem::path& dir, const OutputFolderKind& kind, bool overwrite);

// The marker of a `mimic retarget` output (also each take folder of `batch --do retarget` and each
// run folder of validate-character): motion.json whose provenance carries mimic_version.
bool has_mimic_motion_json(const std::filesystem::path& dir);

// The files `mimic retarget` writes into its folder.
const OutputFolderKind& retarget_output_kind();

}  // namespace mimic
