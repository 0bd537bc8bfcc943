// Parsing the command line: CLI11's, plus a message naming the subcommands
// (and the nearest one to a misspelt name) when none was chosen.
#pragma once

#include "app/cli/commands.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace trayseg::cli {

// Optimal string alignment distance: insertions, deletions, substitutions
// and swaps of two neighbouring characters each count 1 ("rnu" -> "run": 1).
std::size_t edit_distance(const std::string& a, const std::string& b);

// The name nearest to `word` by edit_distance (the first on ties), if it is
// within max(2, word.size() / 3) edits; "" otherwise.
std::string nearest_name(const std::string& word, const std::vector<std::string>& names);

// The message (without "error: ") for a command line that chose no
// subcommand: `word` is its first argument that is not an option ("" if
// there is none); it names every subcommand, and the nearest to `word`.
std::string no_subcommand_message(const std::string& word, const std::vector<std::string>& names);

// Parses argv into `app`. Returns the exit code when the program ends here
// (0 after --help or --version, 2 for a bad command line, its message on
// stderr), nothing when one of `commands` is to run.
std::optional<int> parse_command_line(CLI::App& app, const std::vector<Subcommand>& commands, int argc,
                                      char** argv);

}  // namespace trayseg::cli
