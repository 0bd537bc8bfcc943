#include "render/plot.hpp"

#include "app/util/shell.hpp"

#include <cstdlib>
#include <fstream>
#include <sys/wait.h>

namespace trayseg {

PlotResult gnuplot_figure(const std::filesystem::path& dir, const std::string& name, const std::string& script) {
  PlotResult r;
  const std::filesystem::path gp = dir / (name + ".gp");
  {
    std::ofstream f(gp);
    f << script;
    if (!f) {
      r.message = "cannot write " + gp.string();
      return r;
    }
  }
  const std::string cmd = "cd " + shell_quote(dir.string()) + " && gnuplot " + shell_quote(name + ".gp") + " 2>&1";
  const int status = std::system(cmd.c_str());
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    r.message = WIFEXITED(status) && WEXITSTATUS(status) == 127
                    ? "gnuplot is not installed (apt-get install gnuplot-nox); " + gp.string() + " is written"
                    : "gnuplot failed on " + gp.string();
    return r;
  }
  r.ok = true;
  return r;
}

}  // namespace trayseg
