#include "app/io/dump.hpp"

#include <cerrno>
#include <cstdlib>
#include <type_traits>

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

std::string dump_frame_text(double time, std::uint64_t step, double Lx, double Ly, const DiscState& s) {
  std::ostringstream os;
  write_dump_frame(os, time, step, Lx, Ly, s);
  return os.str();
}

namespace {

// The refusal names the file and line. Bytes of the input quoted in `what`
// are shown as '?' where they are control characters: a NUL, say, would
// cut the message short.
[[noreturn]] void bad(const std::string& path, std::size_t line, std::string what) {
  for (char& c : what)
    if ((unsigned char)c < 0x20 || c == 0x7f) c = '?';
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

// A whole line as one number (nan and inf included, as the writer may
// write them), or a refusal naming the file and line.
template <class T> T parse_number(const std::string& path, std::size_t line, const std::string& text,
                                  const char* what) {
  const char* b = text.c_str();
  char* e = nullptr;
  errno = 0;
  T v{};
  if constexpr (std::is_floating_point_v<T>) v = std::strtod(b, &e);
  else v = T(std::strtoll(b, &e, 10));
  while (e && (*e == ' ' || *e == '\t' || *e == '\r')) ++e;
  if (e == b || !e || *e != '\0' || errno == ERANGE)
    bad(path, line, std::string(what) + " must be a number, got '" + text.substr(0, 40) + "'");
  return v;
}

// One number of an atom line. Out of range is no refusal here: an
// underflow reads as the tiny value it is, an overflow as inf, which the
// checks of each column then refuse by name.
double parse_value(const std::string& path, std::size_t line, const std::string& token, const std::string& column) {
  const char* b = token.c_str();
  char* e = nullptr;
  const double v = std::strtod(b, &e);
  if (e == b || *e != '\0') bad(path, line, column + " must be a number, got '" + token.substr(0, 40) + "'");
  return v;
}

std::string token_text(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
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
  double xlo = 0, ylo = 0;   // box corner of the current frame (cm)
  bool have_count = false, have_box = false;  // this frame's NUMBER OF ATOMS and BOX BOUNDS seen
  std::size_t count = 0;                      // this frame's atoms
  auto next = [&](const char* what) {
    if (!std::getline(in, line)) bad(path, ln, std::string("file ends before ") + what);
    ++ln;
    return line;
  };
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty()) continue;
    if (line == "ITEM: UNITS") {
      // LAMMPS's dump_modify units yes: once, before the first frame.
      std::string u;
      std::istringstream(next("the unit style")) >> u;
      if (u != "cgs")
        bad(path, ln, "ITEM: UNITS is '" + u + "'; trayseg reads cgs dumps only (cm, g, s)");
    } else if (line == "ITEM: TIME") {
      cur.time = parse_number<double>(path, ln + 1, next("the time"), "the time");
    } else if (line == "ITEM: TIMESTEP") {
      const long long st = parse_number<long long>(path, ln + 1, next("the time step"), "the time step");
      if (st < 0) bad(path, ln, "the time step must be >= 0");
      cur.step = std::uint64_t(st);
      have_step = true;
    } else if (line == "ITEM: NUMBER OF ATOMS") {
      const long long n = parse_number<long long>(path, ln + 1, next("the number of atoms"), "the number of atoms");
      if (n < 0 || n > 100000000) bad(path, ln, "implausible number of atoms " + std::to_string(n));
      count = std::size_t(n);  // the discs are allocated as their lines are read
      have_count = true;
    } else if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      // "ITEM: BOX BOUNDS pp ff pp": the first flag pair tells whether x is periodic.
      std::istringstream fs(line.substr(16));
      std::vector<std::string> flags;
      for (std::string f; fs >> f;) flags.push_back(f);
      if (flags.size() > 3) bad(path, ln, "a triclinic box (" + line.substr(17) + ") is not a tray");
      // The tray is periodic in x: a dump that says otherwise is not one of
      // its states (its x would be read as wrapped and written back as such).
      if (!flags.empty() && flags[0] != "pp")
        bad(path, ln, "x boundary is '" + flags[0].substr(0, 20) + "'; a tray is periodic in x (pp)");
      // Exactly two numbers per bounds line, "lo hi".
      auto bounds = [&](const char* what, double& lo, double& hi) {
        const std::string text = next(what);
        const char* b = text.c_str();
        char* e = nullptr;
        lo = std::strtod(b, &e);
        const bool lo_ok = e != b;
        const char* m = e;
        hi = std::strtod(m, &e);
        const bool hi_ok = lo_ok && e != m;
        while (e && (*e == ' ' || *e == '\t' || *e == '\r')) ++e;
        if (!hi_ok || *e != '\0' || !(hi > lo) || !std::isfinite(hi - lo))
          bad(path, ln, std::string("expected two finite numbers lo < hi for ") + what + ", got '" +
                            text.substr(0, 40) + "'");
      };
      double hi;
      bounds("the x bounds", xlo, hi);
      cur.Lx = hi - xlo;
      bounds("the y bounds", ylo, hi);
      cur.Ly = hi - ylo;
      next("the z bounds");
      have_box = true;
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      if (!have_step) bad(path, ln, "ITEM: ATOMS before ITEM: TIMESTEP");
      if (!have_count) bad(path, ln, "ITEM: ATOMS before ITEM: NUMBER OF ATOMS");
      if (!have_box) bad(path, ln, "ITEM: ATOMS before ITEM: BOX BOUNDS");
      std::istringstream hs(line.substr(11));
      std::map<std::string, int> col;
      std::string name;
      int ncol = 0;
      std::vector<std::string> names;
      while (hs >> name) {
        col[name] = ncol++;
        names.push_back(name);
      }
      for (const char* need : {"id", "type", "radius", "x", "y"})
        if (!col.count(need)) bad(path, ln, std::string("ITEM: ATOMS lacks column '") + need + "'");
      const std::size_t n = count;
      std::vector<double> v(static_cast<std::size_t>(ncol));
      // Lines first, then the discs: a header that announces more atoms
      // than the file holds fails at its end without a huge allocation.
      std::vector<std::string> lines;
      for (std::size_t k = 0; k < n; ++k) lines.push_back(next("all atoms are listed"));
      cur.discs.resize(n);
      std::vector<char> seen(n, 0);
      const std::size_t first_line = ln + 1 - n;
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t ln = first_line + k;  // shadows: messages name the atom's line
        // Token by token, so that nan and inf are read and then refused by name.
        std::istringstream ls(lines[k]);
        std::string token;
        for (int c = 0; c < ncol; ++c) {
          if (!(ls >> token))
            bad(path, ln, "expected " + std::to_string(ncol) + " numbers (" + lines[k].substr(0, 60) + ")");
          v[std::size_t(c)] = parse_value(path, ln, token, names[std::size_t(c)]);
        }
        const double id = v[std::size_t(col["id"])];
        if (!(id >= 1 && id <= double(n)) || seen[std::size_t(id) - 1])
          bad(path, ln, "atom id must be 1.." + std::to_string(n) + ", each once");
        const std::size_t i = std::size_t(id) - 1;
        seen[i] = 1;
        const double tv = v[std::size_t(col["type"])];  // compared as read: any double may stand here
        if (tv != 1 && tv != 2) bad(path, ln, "type must be 1 (big) or 2 (small)");
        const int type = int(tv);
        const double r = v[std::size_t(col["radius"])];
        if (!(r > 0) || !std::isfinite(r)) bad(path, ln, "radius must be > 0");
        auto& d = cur.discs;
        d.species[i] = std::uint8_t(type - 1);
        d.diameter[i] = 2 * r;
        // Positions relative to the box corner (0 for trayseg's own dumps);
        // LAMMPS wraps periodic coordinates only when it rebuilds its
        // neighbour lists, so x may lie slightly outside the box: wrap it.
        double x = v[std::size_t(col["x"])] - xlo;
        if (x < 0 || x >= cur.Lx) {
          x = std::fmod(x, cur.Lx);
          if (x < 0) x += cur.Lx;
          if (x >= cur.Lx) x -= cur.Lx;
        }
        d.x[i] = x;
        d.y[i] = v[std::size_t(col["y"])] - ylo;
        d.vx[i] = col.count("vx") ? v[std::size_t(col["vx"])] : 0.0;
        d.vy[i] = col.count("vy") ? v[std::size_t(col["vy"])] : 0.0;
        d.fixed[i] = 0;
        for (const char* c : {"x", "y", "vx", "vy"})
          if (col.count(c) && !std::isfinite(v[std::size_t(col[c])]))
            bad(path, ln, std::string(c) + " = " + token_text(v[std::size_t(col[c])]) +
                              ": positions and velocities must be finite");
      }
      frames.push_back(cur);
      cur = DumpFrame{};
      cur.time = std::numeric_limits<double>::quiet_NaN();
      have_step = have_count = have_box = false;
    } else {
      bad(path, ln, "unexpected line '" + line.substr(0, 60) + "'");
    }
  }
  return frames;
}

}  // namespace trayseg
