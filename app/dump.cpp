#include "dump.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace trayseg {

void write_dump_frame(std::ostream& out, double time, std::uint64_t step, double Lx, double Ly,
                      const DiscState& s) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "ITEM: TIME\n%.17g\nITEM: TIMESTEP\n%llu\nITEM: NUMBER OF ATOMS\n%zu\n"
                "ITEM: BOX BOUNDS pp ff pp\n0 %.17g\n0 %.17g\n-0.5 0.5\n"
                "ITEM: ATOMS id type radius x y vx vy\n",
                time, static_cast<unsigned long long>(step), s.size(), Lx, Ly);
  out << buf;
  for (std::size_t i = 0; i < s.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%zu %d %.17g %.17g %.17g %.17g %.17g\n", i + 1,
                  int(s.species[i]) + 1, 0.5 * s.diameter[i], s.x[i], s.y[i], s.vx[i], s.vy[i]);
    out << buf;
  }
}

namespace {

[[noreturn]] void bad(const std::string& path, std::size_t line, const std::string& what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

}  // namespace

std::vector<DumpFrame> read_dump(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open dump file");
  std::vector<DumpFrame> frames;
  std::string line;
  std::size_t ln = 0;
  DumpFrame cur;
  cur.time = std::numeric_limits<double>::quiet_NaN();
  bool have_step = false;
  auto next = [&](const char* what) {
    if (!std::getline(in, line)) bad(path, ln, std::string("file ends before ") + what);
    ++ln;
    return line;
  };
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty()) continue;
    if (line == "ITEM: TIME") {
      cur.time = std::stod(next("the time"));
    } else if (line == "ITEM: TIMESTEP") {
      cur.step = std::stoull(next("the time step"));
      have_step = true;
    } else if (line == "ITEM: NUMBER OF ATOMS") {
      const long long n = std::stoll(next("the number of atoms"));
      if (n < 0 || n > 100000000) bad(path, ln, "implausible number of atoms " + std::to_string(n));
      cur.discs.resize(std::size_t(n));
    } else if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      double lo, hi;
      std::istringstream(next("the x bounds")) >> lo >> hi;
      cur.Lx = hi - lo;
      std::istringstream(next("the y bounds")) >> lo >> hi;
      cur.Ly = hi - lo;
      next("the z bounds");
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      if (!have_step) bad(path, ln, "ITEM: ATOMS before ITEM: TIMESTEP");
      std::istringstream hs(line.substr(11));
      std::map<std::string, int> col;
      std::string name;
      int ncol = 0;
      while (hs >> name) col[name] = ncol++;
      for (const char* need : {"id", "type", "radius", "x", "y"})
        if (!col.count(need)) bad(path, ln, std::string("ITEM: ATOMS lacks column '") + need + "'");
      const std::size_t n = cur.discs.size();
      std::vector<double> v(static_cast<std::size_t>(ncol));
      std::vector<char> seen(n, 0);
      for (std::size_t k = 0; k < n; ++k) {
        std::istringstream ls(next("all atoms are listed"));
        for (int c = 0; c < ncol; ++c)
          if (!(ls >> v[std::size_t(c)])) bad(path, ln, "expected " + std::to_string(ncol) + " numbers");
        const double id = v[std::size_t(col["id"])];
        if (!(id >= 1 && id <= double(n)) || seen[std::size_t(id) - 1])
          bad(path, ln, "atom id must be 1.." + std::to_string(n) + ", each once");
        const std::size_t i = std::size_t(id) - 1;
        seen[i] = 1;
        const int type = int(v[std::size_t(col["type"])]);
        if (type != 1 && type != 2) bad(path, ln, "type must be 1 (big) or 2 (small)");
        const double r = v[std::size_t(col["radius"])];
        if (!(r > 0) || !std::isfinite(r)) bad(path, ln, "radius must be > 0");
        auto& d = cur.discs;
        d.species[i] = std::uint8_t(type - 1);
        d.diameter[i] = 2 * r;
        d.x[i] = v[std::size_t(col["x"])];
        d.y[i] = v[std::size_t(col["y"])];
        d.vx[i] = col.count("vx") ? v[std::size_t(col["vx"])] : 0.0;
        d.vy[i] = col.count("vy") ? v[std::size_t(col["vy"])] : 0.0;
        d.fixed[i] = 0;
        if (!std::isfinite(d.x[i] + d.y[i] + d.vx[i] + d.vy[i]))
          bad(path, ln, "positions and velocities must be finite");
      }
      frames.push_back(cur);
      cur = DumpFrame{};
      cur.time = std::numeric_limits<double>::quiet_NaN();
      have_step = false;
    } else {
      bad(path, ln, "unexpected line '" + line.substr(0, 60) + "'");
    }
  }
  return frames;
}

}  // namespace trayseg
