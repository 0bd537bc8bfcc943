// Figures through gnuplot (Debian's gnuplot-nox, installed by .ci/setup).
// Each figure's script stays beside its PNG and reads the CSV the command
// wrote, so a user can restyle and redraw it with `gnuplot NAME.gp`.
#pragma once

#include <filesystem>
#include <string>

namespace trayseg {

struct PlotResult {
  bool ok = false;
  std::string message;  // why not, if not
  std::string output;   // what gnuplot printed (its warnings and errors)
};

// Writes `script` to dir/name.gp (a checked write) and runs gnuplot on it
// inside dir; gnuplot's output is kept in PlotResult::output, not printed.
// Without gnuplot (or when it fails) the script is still there to rerun.
PlotResult gnuplot_figure(const std::filesystem::path& dir, const std::string& name, const std::string& script);

}  // namespace trayseg
