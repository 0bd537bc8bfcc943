// The output folder of a command: checked before any work starts, so that
// a refusal leaves nothing behind and nothing already written is lost.
#pragma once

#include "app/io/scenario.hpp"
#include "app/setup/resources.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace trayseg {

// The first step of every command that writes a run folder: load and check
// the scenario (warnings to stderr), refuse one that does not fit this
// machine's memory (check_resources, app/setup/resources.hpp: `resources`
// says how many threads and which backends the command uses) and an output
// folder that is not empty unless `force`; then say on stderr how long the
// packing and the run are expected to take when that is more than a
// minute. `out_given`: the folder came from --out (false: it is the
// command's default, and a refusal names it so). Throws ScenarioError.
Scenario load_for_output(const std::string& file, const std::vector<std::string>& overrides,
                         const std::filesystem::path& out, bool force, bool out_given = true,
                         const ResourceOptions& resources = {});

// Its folder check alone, for commands without a scenario file: a non-empty
// folder needs `force`, a file is never one, and a folder that cannot be
// made (a missing or read-only parent) is refused; the message names
// "--out DIR", or "the default output folder DIR" when !out_given. Throws
// ScenarioError.
void check_output_folder(const std::filesystem::path& out, bool force, bool out_given = true);

// Files an earlier run in the folder may have left that a new run does not
// necessarily write again: its videos and snapshots (this run may have
// --no-video or other snapshot times), checkpoints, a failure state, and
// what `trayseg render` and `trayseg analyze` wrote from its dump. A --force
// run removes them, so that they cannot be mistaken for its own (the main
// outputs are rewritten anyway); a user's own files stay.
void remove_stale_run_files(const std::filesystem::path& out);

}  // namespace trayseg
