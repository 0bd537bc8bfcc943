#include "render/plot.hpp"

#include "app/util/shell.hpp"

#include <cstdio>
#include <fstream>
#include <sys/wait.h>

namespace trayseg {

namespace {

// The last line gnuplot printed, for a message.
std::string last_line(const std::string& out) {
  std::size_t end = out.find_last_not_of("\n\r ");
  if (end == std::string::npos) return "";
  const std::size_t begin = out.rfind('\n', end);
  std::string line = out.substr(begin == std::string::npos ? 0 : begin + 1, end + 1 - (begin == std::string::npos ? 0 : begin + 1));
  if (line.size() > 300) line = line.substr(0, 300) + "...";
  return line;
}

}  // namespace

PlotResult gnuplot_figure(const std::filesystem::path& dir, const std::string& name, const std::string& script) {
  PlotResult r;
  const std::filesystem::path gp = dir / (name + ".gp");
  {
    std::ofstream f(gp, std::ios::binary | std::ios::trunc);
    f << script;
    f.flush();
    if (!f) {
      r.message = "cannot write " + gp.string();
      return r;
    }
  }
  const std::string cmd = "cd " + shell_quote(dir.string()) + " && gnuplot " + shell_quote(name + ".gp") + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) {
    r.message = "cannot start gnuplot; " + gp.string() + " is written";
    return r;
  }
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int status = pclose(p);
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
      r.message = "gnuplot is not installed (apt-get install gnuplot-nox); " + gp.string() + " is written";
    } else {
      const std::string why = last_line(r.output);
      r.message = "gnuplot failed on " + gp.string() + (why.empty() ? "" : ": " + why);
    }
    return r;
  }
  r.ok = true;
  return r;
}

}  // namespace trayseg
