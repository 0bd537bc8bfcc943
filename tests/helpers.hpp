// Shared builders for the tests: the paper's model with switches for the
// parts a test isolates, small hand-made states; and for the tests that run
// the binary: scenarios, temporary folders unique to the process, the exit
// code of a command, files read back.
#pragma once

#include "app/studies/accuracy.hpp"
#include "physics/backend.hpp"
#include "physics/analysis/observables.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace trayseg::test {

// The paper's parameters (physics.md) with drive and noise as asked.
inline Model paper_model(double dt, bool drive, bool noise) {
  Model m;
  m.dt = dt;
  m.drive = drive ? TrayDrive{1.2, 12.0} : TrayDrive{0.0, 0.0};
  m.Gamma = noise ? 0.2 : 0.0;
  return m;
}

// No tray drag at all (tau -> infinity): isolated collisions and momentum tests.
inline Model frictionless(Model m) {
  for (auto& s : m.species) s.drag = 1e-300;
  return m;
}

inline void add_disc(DiscState& d, int species, double diameter, double x, double y, double vx,
                     double vy) {
  d.x.push_back(x); d.y.push_back(y); d.vx.push_back(vx); d.vy.push_back(vy);
  d.diameter.push_back(diameter);
  d.species.push_back(std::uint8_t(species));
  d.fixed.push_back(0);
}

inline double total_px(const DiscState& d, const Model& m) {
  double p = 0;
  for (std::size_t i = 0; i < d.size(); ++i) p += m.species[d.species[i]].mass * d.vx[i];
  return p;
}

// Two discs of species sa and sb (D = 1 or 0.7 cm) approaching head-on along
// x at relative speed v (cm/s) with equal and opposite momenta, their
// surfaces `gap` apart (cm); sb < 0: one disc falling on the wall y = 0.
inline DiscState head_on_pair(const Model& m, int sa, int sb, double v, double gap) {
  const double Da = sa == 0 ? 1.0 : 0.7, Db = sb == 0 ? 1.0 : 0.7;
  DiscState d;
  if (sb < 0) {
    add_disc(d, sa, Da, 20.0, Da / 2 + gap, 0.0, -v);
  } else {
    const double Ma = m.species[sa].mass, Mb = m.species[sb].mass;
    add_disc(d, sa, Da, 20.0 - Da / 2 - gap / 2, 10.0, v * Mb / (Ma + Mb), 0.0);
    add_disc(d, sb, Db, 20.0 + Db / 2 + gap / 2, 10.0, -v * Ma / (Ma + Mb), 0.0);
  }
  return d;
}

// Sums of M v_a^2 per species over velocity components and samples: the
// noise-only temperature tests' statistics.
struct EnergyMoments {
  double sum[2] = {0, 0}, sum2[2] = {0, 0}, count[2] = {0, 0};
  void add(const DiscState& s, const Model& m) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      const int sp = s.species[i];
      for (double v : {s.vx[i], s.vy[i]}) {
        const double e = m.species[sp].mass * v * v;
        sum[sp] += e;
        sum2[sp] += e * e;
        count[sp] += 1;
      }
    }
  }
  double mean(int sp) const { return sum[sp] / count[sp]; }
  double variance(int sp) const { return sum2[sp] / count[sp] - mean(sp) * mean(sp); }
};

// Least-squares fit of a sin(wt) + b cos(wt) + c: amplitude and lag behind
// sin(w t) (rad); the one `trayseg accuracy` uses (app/studies/accuracy.hpp).
using Fit = trayseg::accuracy::Sinusoid;
using trayseg::accuracy::fit_sinusoid;

// The repository's stripes scenario (scenarios/stripes.toml).
inline const std::string kStripes = std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml";

// A scenario file's text with the keys it needs and the defaults for the
// rest: 1 s, area fractions 0.30 big and 0.34 small.
inline const std::string kBaseScenario = R"(
[run]
duration = 1.0
[species.big]
area_fraction = 0.30
[species.small]
area_fraction = 0.34
)";

// A path in the temporary folder, unique to this process: the test
// processes of ctest -j, and those of other build folders, run beside it.
inline std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("trayseg_test_" + std::to_string(::getpid()) + "_" + name);
}

// temp_path(name), with what an earlier test left there removed.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path d = temp_path(name);
  std::filesystem::remove_all(d);
  return d;
}

// fresh_dir(name), made as an empty folder.
inline std::filesystem::path empty_dir(const std::string& name) {
  const std::filesystem::path d = fresh_dir(name);
  std::filesystem::create_directories(d);
  return d;
}

// Exit code of a shell command (-1 when a signal ended it).
inline int shell(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// The shell redirection that discards a command's stdout and stderr.
inline const std::string kDiscardOutput = ">/dev/null 2>&1";

// Exit code of `trayseg ARGS`, its output redirected as `redirect` says
// (the default discards stderr only).
inline int run_trayseg(const std::string& args, const std::string& redirect = "2>/dev/null") {
  return shell(std::string(TRAYSEG_BINARY) + " " + args + " " + redirect);
}

// A file's bytes ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A file's lines.
inline std::vector<std::string> lines_of(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// A CSV file as rows of cells; a line ending in ',' has an empty last cell.
inline std::vector<std::vector<std::string>> read_csv_cells(const std::filesystem::path& p) {
  std::vector<std::vector<std::string>> rows;
  for (const std::string& line : lines_of(p)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

// Standard output of a shell command.
inline std::string run_capture(const std::string& cmd) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  if (!p) return "";
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof buf, p.get())) out += buf;
  return out;
}

}  // namespace trayseg::test
