// Option checks shared by the subcommands, whose messages say what is
// allowed (CLI11's own print the whole range of a double).
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace trayseg::cli {

// A finite number > 0.
CLI::Validator positive_real();
// A whole number in [lo, hi].
CLI::Validator int_range(long lo, long hi);
// A whole number >= 1.
CLI::Validator positive_int();

// Adds --out (output folder or file) bound to `out`. An explicitly empty
// value (--out "") is refused, not taken as "not given": exit 2 with a
// message saying to name a folder or leave the option out for the default.
CLI::Option* add_out_option(CLI::App* c, std::string& out, const std::string& what);

// --no-X sets `on` to false (CLI11's "!--no-X" shows a default of {false}
// in the help, which reads as the opposite).
void off_flag(CLI::App* c, const std::string& name, bool& on, const std::string& what);

}  // namespace trayseg::cli
