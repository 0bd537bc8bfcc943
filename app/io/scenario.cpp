#include "app/io/scenario.hpp"

#include "app/setup/scenario_checks.hpp"
#include "app/util/format.hpp"

#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <variant>

namespace trayseg {
namespace {

using RealRef = double& (*)(Scenario&);
using OptRealRef = std::optional<double>& (*)(Scenario&);
using IntRef = std::int64_t& (*)(Scenario&);
using Int32Ref = int& (*)(Scenario&);
using OptIntRef = std::optional<std::int64_t>& (*)(Scenario&);
using SeedRef = std::uint64_t& (*)(Scenario&);
using StrRef = std::string& (*)(Scenario&);
using RealListRef = std::vector<double>& (*)(Scenario&);
using BoolRef = bool& (*)(Scenario&);
using Ref = std::variant<RealRef, OptRealRef, IntRef, Int32Ref, OptIntRef, SeedRef, StrRef, RealListRef, BoolRef>;

enum class Bound { Any, Positive, NonNegative, Fraction01, Restitution, AtLeastOne };

struct Key {
  const char* path;
  Ref ref;
  Bound bound;
  const char* doc;  // meaning and unit
  std::vector<std::string> choices = {};
};

#define REF(member) [](Scenario& s) -> auto& { return s.member; }

const std::vector<Key>& schema() {
  static const std::vector<Key> keys = {
      {"run.duration", RealRef(REF(duration)), Bound::Positive, "simulated time (s)"},
      {"run.dt", RealRef(REF(dt)), Bound::Positive, "time step (s); the paper uses 6e-6"},
      {"run.seed", SeedRef(REF(seed)), Bound::NonNegative, "keys every random number (integer, no unit)"},
      {"run.backend", StrRef(REF(backend)), Bound::Any, "physics backend", {"reference", "box2d"}},
      {"run.dump_interval", RealRef(REF(dump_interval)), Bound::Positive,
       "time between frames of dump.lammpstrj (s)"},
      {"run.series_interval", RealRef(REF(series_interval)), Bound::Positive,
       "time between rows of series.csv (s); not given: one drive period 1/tray.frequency when the tray is "
       "driven, else 0.1"},
      {"tray.Lx", RealRef(REF(Lx)), Bound::Positive, "tray length along the drive, periodic (cm)"},
      {"tray.Ly", RealRef(REF(Ly)), Bound::Positive, "tray width between the walls (cm)"},
      {"tray.amplitude", RealRef(REF(amplitude)), Bound::NonNegative, "drive amplitude A (cm)"},
      {"tray.frequency", RealRef(REF(frequency)), Bound::NonNegative, "drive frequency nu (Hz)"},
      {"contact.kn", RealRef(REF(kn)), Bound::Positive, "normal spring constant k_n (g/s^2)"},
      {"contact.restitution", RealRef(REF(restitution)), Bound::Restitution,
       "normal restitution e of every pair and wall (1)"},
      {"noise.Gamma", RealRef(REF(Gamma)), Bound::NonNegative,
       "white-noise strength Gamma (g^2 cm^2 s^-3); 0 = no noise"},
      {"noise.distribution", StrRef(REF(noise_distribution)), Bound::Any,
       "unit-variance variates of the noise impulses: uniform (as LAMMPS fix langevin; 2.4x "
       "faster than Box-Muller) or gaussian", {"uniform", "gaussian"}},
      {"species.big.mass", RealRef(REF(big.mass)), Bound::Positive, "disc mass M_b (g)"},
      {"species.big.drag", RealRef(REF(big.drag)), Bound::Positive, "tray drag mu_b (g/s)"},
      {"species.big.diameter", RealRef(REF(big.diameter)), Bound::Positive, "mean diameter (cm)"},
      {"species.big.diameter_sd", RealRef(REF(big.diameter_sd)), Bound::NonNegative,
       "standard deviation of the diameter (cm); Gaussian cut at +-3 sd"},
      {"species.big.area_fraction", OptRealRef(REF(big.area_fraction)), Bound::Fraction01,
       "area fraction Phi_b, eq. (6) (1); or give count; neither: 0.30 (the stripes point)"},
      {"species.big.count", OptIntRef(REF(big.count)), Bound::NonNegative,
       "number of discs (discs); or give area_fraction"},
      {"species.small.mass", RealRef(REF(small.mass)), Bound::Positive, "disc mass M_s (g)"},
      {"species.small.drag", RealRef(REF(small.drag)), Bound::Positive, "tray drag mu_s (g/s)"},
      {"species.small.diameter", RealRef(REF(small.diameter)), Bound::Positive,
       "mean diameter (cm)"},
      {"species.small.diameter_sd", RealRef(REF(small.diameter_sd)), Bound::NonNegative,
       "standard deviation of the diameter (cm); Gaussian cut at +-3 sd"},
      {"species.small.area_fraction", OptRealRef(REF(small.area_fraction)), Bound::Fraction01,
       "area fraction Phi_s, eq. (6) (1); or give count; neither: 0.34 (the stripes point)"},
      {"species.small.count", OptIntRef(REF(small.count)), Bound::NonNegative,
       "number of discs; or give area_fraction"},
      {"init.kind", StrRef(REF(init_kind)), Bound::Any,
       "initial state: mixed, layers (big below Ly/2, small above), file (a dump)",
       {"mixed", "layers", "file"}},
      {"init.file", StrRef(REF(init_file)), Bound::Any,
       "dump file, or run folder holding dump.lammpstrj, for kind = \"file\"; a relative path is looked up in "
       "the scenario file's folder first (as an include), then in the working directory; the resolved "
       "scenario holds the absolute path found"},
      {"init.frame", IntRef(REF(init_frame)), Bound::Any,
       "frame of that dump (frame index, 0-based; -1 = the last)"},
      {"init.max_overlap", RealRef(REF(init_max_overlap)), Bound::Fraction01,
       "largest overlap / D accepted in a mixed or layered start (1): 0 = overlap-free; mixed states "
       "above a total area fraction of about 0.86 need > 0 (a compressed start, relaxed by the dynamics)"},
      {"reference.skin", RealRef(REF(skin)), Bound::Positive,
       "neighbour-list skin of the reference backend (cm)"},
      {"box2d.dt", RealRef(REF(box2d_dt)), Bound::NonNegative,
       "time step of the Box2D backend (s); 0 = from the total area fraction: 1e-3 up to 0.70, "
       "2e-4 up to 0.82, 1e-4 above (Box2D needs v dt well below the gaps)"},
      {"box2d.velocity_iterations", Int32Ref(REF(box2d.velocity_iterations)), Bound::AtLeastOne,
       "contact-solver velocity iterations per Step (1)"},
      {"box2d.position_iterations", Int32Ref(REF(box2d.position_iterations)), Bound::NonNegative,
       "overlap-correction iterations per Step, positions only (1)"},
      {"box2d.substeps", Int32Ref(REF(box2d.substeps)), Bound::AtLeastOne,
       "b2World::Step calls per time step; drag and noise once per step (1)"},
      {"box2d.warm_starting", BoolRef(REF(box2d.warm_starting)), Bound::Any,
       "Box2D warm starting (bool); off: with e = 0.8 it blew up dense states"},
      {"box2d.continuous", BoolRef(REF(box2d.continuous)), Bound::Any,
       "time-of-impact collision (bool); off: the walls are thick and speeds are capped at 2 cm per Step"},
      {"box2d.double_positions", BoolRef(REF(box2d.double_positions)), Bound::Any,
       "keep positions in double beside Box2D's floats (bool; slow drifts far from x = Lx/2 survive)"},
      {"box2d.wrap_hysteresis", RealRef(REF(box2d.wrap_hysteresis)), Bound::NonNegative,
       "distance past the seam before a disc is wrapped (cm)"},
      {"box2d.ghost_margin", RealRef(REF(box2d.ghost_margin)), Bound::Positive,
       "extra width of the seam's ghost strip, must exceed v_max dt (cm)"},
      {"box2d.wall_thickness", RealRef(REF(box2d.wall_thickness)), Bound::Positive,
       "thickness of the wall boxes (cm)"},
      {"video.fps", RealRef(REF(video_fps)), Bound::Positive, "frames per second of video.mp4 (1/s)"},
      {"video.speedup", RealRef(REF(video_speedup)), Bound::Positive,
       "simulated seconds per second of video (1)"},
      {"video.pixels_per_cm", RealRef(REF(video_pixels_per_cm)), Bound::Positive,
       "scale (px/cm), lowered to fit 1920 px"},
      {"video.color", StrRef(REF(video_color)), Bound::Any,
       "disc colours: species (Okabe-Ito blue/orange) or speed (viridis, 0-20 cm/s)",
       {"species", "speed"}},
      {"video.view", StrRef(REF(video_view)), Bound::Any,
       "full tray, a window of it (paper Fig. 4), or the length folded into rows",
       {"full", "window", "fold"}},
      {"video.window_x0", RealRef(REF(video_window_x0)), Bound::Any, "window: left edge (cm)"},
      {"video.window_width", RealRef(REF(video_window_width)), Bound::NonNegative,
       "window: width (cm); 0 = Lx/4"},
      {"video.snapshots", RealListRef(REF(video_snapshots)), Bound::NonNegative,
       "times of PNG snapshots snapshot_<t>s.png (s)"},
      {"video.whole_periods", BoolRef(REF(video_whole_periods)), Bound::Any,
       "round the frame interval speedup / fps to the nearest whole number (at least 1) of drive periods "
       "when the tray is driven, so that the tray stands still from frame to frame (bool)"},
      {"checkpoint.interval", RealRef(REF(checkpoint_interval)), Bound::NonNegative,
       "wall time between checkpoints of the run (s); 0 = none (SIGINT, SIGTERM and a failure still write "
       "one); trayseg resume DIR continues from the last"},
  };
  return keys;
}
#undef REF

const Key* find_key(const std::string& path) {
  for (const Key& k : schema())
    if (path == k.path) return &k;
  return nullptr;
}

std::string known_keys_under(const std::string& prefix) {
  std::string out;
  for (const Key& k : schema()) {
    const std::string p = k.path;
    if (p.rfind(prefix, 0) == 0) out += (out.empty() ? "" : ", ") + p;
  }
  return out;
}

std::string table_prefix(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot + 1);
}

// "4e+01" -> "4e1", "6e-06" -> "6e-6" (TOML and strtod read both).
std::string tidy_exponent(std::string s) {
  const std::size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::size_t i = e + 1;
  std::string sign;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) {
    if (s[i] == '-') sign = "-";
    ++i;
  }
  while (i + 1 < s.size() && s[i] == '0') ++i;
  return s.substr(0, e + 1) + sign + s.substr(i);
}

// The shortest text that reads back as v exactly (exact_number), valid as
// TOML: a tidy exponent ("6e-6", "1e16") and ".0" after a whole number in
// plain digits ("40.0", not "40", which TOML reads as an integer).
std::string format_real(double v) {
  std::string s = tidy_exponent(exact_number(v));
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // "n": inf and nan are TOML as they are
  return s;
}

// A derived number for a message: four significant digits.
std::string format_short(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return tidy_exponent(buf);
}

// A limit for a message: four significant digits, rounded down, so that a
// value taken from the message stays within the limit.
std::string format_limit(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  double r = std::strtod(buf, nullptr);
  if (r > v) {
    const double scale = std::pow(10.0, std::floor(std::log10(v)) - 3);
    std::snprintf(buf, sizeof buf, "%.3e", r - scale);
  }
  std::snprintf(buf, sizeof buf, "%.4g", std::strtod(buf, nullptr));
  return tidy_exponent(buf);
}

std::string format_string(const std::string& s) {
  std::ostringstream os;
  os << toml::value<std::string>(s);
  return os.str();
}

// Text for a TOML comment: control characters (a newline would end the
// comment) as \n, \r, \t or \xNN, and every byte above 0x7f as \xNN (it
// may not be UTF-8, which a comment must be).
std::string comment_text(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (u >= 0x20 && u < 0x7f) {
      out += ch;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += ch == '\n' ? "\\n" : ch == '\r' ? "\\r" : ch == '\t' ? "\\t" : buf;
    }
  }
  return out;
}

std::string node_text(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) return format_real(f->get());  // toml++ prints 17 digits
  std::ostringstream os;
  n.visit([&](auto&& v) { os << v; });
  return os.str();
}

struct Context {
  std::string where;  // file name or "--set k=v"
  bool file = false;  // a file: messages give the line of the value
  int line = 0;       // that line (1-based; 0 = none)
  // The same context at the line of node n (of a file).
  Context at(const toml::node& n) const {
    Context c = *this;
    if (file && n.source().begin.line > 0) c.line = int(n.source().begin.line);
    return c;
  }
  std::string text() const { return where + (line > 0 ? ":" + std::to_string(line) : ""); }
};

[[noreturn]] void fail(const Context& c, const std::string& key, const std::string& value,
                       const std::string& what) {
  throw ScenarioError(c.text() + ": key '" + key + "'" + (value.empty() ? "" : " = " + value) + ": " + what);
}

// "[run], [tray], ...": the tables of the schema, in its order.
std::string table_list() {
  std::string out, last;
  for (const Key& k : schema()) {
    const std::string p = k.path;
    const std::string t = p.substr(0, p.rfind('.'));
    if (t == last) continue;
    last = t;
    out += (out.empty() ? "[" : ", [") + t + "]";
  }
  return out;
}

void check_bound(const Context& c, const Key& k, double v, const std::string& text) {
  const std::string unit = std::string(" (") + k.doc + ")";
  if (!std::isfinite(v)) fail(c, k.path, text, "must be a finite number" + unit);
  switch (k.bound) {
    case Bound::Any: break;
    case Bound::Positive:
      if (!(v > 0)) fail(c, k.path, text, "must be > 0" + unit);
      break;
    case Bound::NonNegative:
      if (!(v >= 0)) fail(c, k.path, text, "must be >= 0" + unit);
      break;
    case Bound::Fraction01:
      if (!(v >= 0 && v < 1)) fail(c, k.path, text, "must be in [0, 1)" + unit);
      break;
    case Bound::AtLeastOne:
      if (!(v >= 1)) fail(c, k.path, text, "must be >= 1" + unit);
      break;
    case Bound::Restitution:
      if (!(v > 0 && v <= 1)) fail(c, k.path, text, "must be in (0, 1]" + unit);
      break;
  }
}

// Store a TOML value into the scenario field of key k, checking type and bounds.
void assign(Scenario& s, const Key& k, const toml::node& n, const Context& where) {
  const Context c = where.at(n);
  const std::string text = node_text(n);
  std::visit(
      [&](auto ref) {
        using R = decltype(ref);
        if constexpr (std::is_same_v<R, RealRef> || std::is_same_v<R, OptRealRef>) {
          if (!n.is_number()) fail(c, k.path, text, std::string("must be a number (") + k.doc + ")");
          const double v = n.is_integer() ? double(*n.value<std::int64_t>()) : *n.value<double>();
          check_bound(c, k, v, text);
          ref(s) = v;
        } else if constexpr (std::is_same_v<R, IntRef> || std::is_same_v<R, Int32Ref> ||
                             std::is_same_v<R, OptIntRef> || std::is_same_v<R, SeedRef>) {
          if (!n.is_integer())
            fail(c, k.path, text, std::string("must be an integer (") + k.doc + ")");
          const std::int64_t v = *n.value<std::int64_t>();
          check_bound(c, k, double(v), text);
          if constexpr (std::is_same_v<R, Int32Ref>) {
            if (v > 1000000) fail(c, k.path, text, std::string("must be at most 1000000 (") + k.doc + ")");
            ref(s) = int(v);
          } else if constexpr (std::is_same_v<R, SeedRef>) {
            ref(s) = std::uint64_t(v);
          } else {
            ref(s) = v;
          }
        } else if constexpr (std::is_same_v<R, BoolRef>) {
          if (!n.is_boolean()) fail(c, k.path, text, std::string("must be true or false (") + k.doc + ")");
          ref(s) = *n.value<bool>();
        } else if constexpr (std::is_same_v<R, RealListRef>) {
          const toml::array* a = n.as_array();
          if (!a) fail(c, k.path, text, std::string("must be an array of numbers (") + k.doc + ")");
          std::vector<double> out;
          for (const toml::node& e : *a) {
            if (!e.is_number())
              fail(c, k.path, text, std::string("must be an array of numbers (") + k.doc + ")");
            const double v = e.is_integer() ? double(*e.value<std::int64_t>()) : *e.value<double>();
            check_bound(c, k, v, text);
            out.push_back(v);
          }
          ref(s) = out;
        } else {
          if (!n.is_string()) fail(c, k.path, text, std::string("must be a string (") + k.doc + ")");
          const std::string v = *n.value<std::string>();
          if (!k.choices.empty()) {
            bool ok = false;
            std::string list;
            for (const auto& ch : k.choices) {
              ok = ok || ch == v;
              list += (list.empty() ? "" : ", ") + ("\"" + ch + "\"");
            }
            if (!ok) fail(c, k.path, text, "must be one of " + list);
          }
          ref(s) = v;
        }
      },
      k.ref);
}

void walk(Scenario& s, const toml::table& t, const std::string& prefix, const Context& c) {
  for (auto&& [name, node] : t) {
    const std::string path = prefix + std::string(name.str());
    const Key* k = find_key(path);
    const std::string under = known_keys_under(path + ".");
    if (const toml::table* sub = node.as_table(); sub && !k) {
      if (under.empty())
        throw ScenarioError(c.at(node).text() + ": unknown table [" + path + "]; tables are " + table_list());
      walk(s, *sub, path + ".", c);
      continue;
    }
    if (!k && !under.empty())  // "tray = 5"
      fail(c.at(node), path, node_text(node), "must be a table ([" + path + "], with keys " + under + ")");
    if (!k) {
      const std::string known = known_keys_under(prefix);
      throw ScenarioError(c.at(node).text() + ": unknown key '" + path + "'" +
                          (prefix.empty() ? "; a scenario has the tables " + table_list()
                                          : "; known keys here: " + known));
    }
    assign(s, *k, node, c);  // a table where a value belongs is refused there, as any wrong type
  }
}

Scenario defaults() {
  Scenario s;
  s.series_interval = std::numeric_limits<double>::quiet_NaN();  // not given: resolve_sampling()
  s.big = SpeciesSpec{1.0, 0.28, 1.0, 0.0, std::nullopt, std::nullopt};
  s.small = SpeciesSpec{0.03, 0.34, 0.7, 0.119, std::nullopt, std::nullopt};
  return s;
}

void apply_override(toml::table& t, const std::string& item) {
  const auto eq = item.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError("--set " + item + ": expected key=value, e.g. run.dt=1e-5");
  const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
  if (!find_key(key)) {
    if (const std::string under = known_keys_under(key + "."); !under.empty())
      throw ScenarioError("--set " + item + ": '" + key + "' is a table; set one of its keys: " + under);
    const std::string known = known_keys_under(table_prefix(key));
    throw ScenarioError("--set " + item + ": unknown key '" + key + "'" +
                        (table_prefix(key).empty() || known.empty() ? "; a scenario has the tables " + table_list()
                                                                    : "; known keys here: " + known));
  }
  // The value is read as TOML (1e-5, 3, "text", true); a bare word is a string.
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed.insert_or_assign("v", value);
  }
  // Walk/create the tables of the dotted path.
  toml::table* cur = &t;
  std::string rest = key;
  for (auto dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
    const std::string part = rest.substr(0, dot);
    rest = rest.substr(dot + 1);
    toml::node* n = cur->get(part);
    if (!n) n = &cur->insert_or_assign(part, toml::table{}).first->second;
    if (!n->is_table()) throw ScenarioError("--set " + item + ": '" + part + "' is not a table");
    cur = n->as_table();
  }
  parsed.get("v")->visit([&](auto&& x) { cur->insert_or_assign(rest, x); });
}

}  // namespace

std::string toml_number(double v) { return format_real(v); }
std::string short_number(double v) { return format_short(v); }
std::string limit_number(double v) { return format_limit(v); }

double Scenario::backend_dt() const {
  if (backend != "box2d") return dt;
  if (box2d_dt > 0) return box2d_dt;
  // Box2D finds a contact one Step late, with overlap up to v_n dt: keep v dt
  // well below the typical gap (box2d-notes.md: 1e-3 s is fine up to 0.70).
  double phi = big.nominal_area_fraction(Lx, Ly) + small.nominal_area_fraction(Lx, Ly);
  if (init_kind == "file") phi = 0.82;  // unknown until the dump is read: be careful
  return phi <= 0.70 ? 1e-3 : phi <= 0.82 ? 2e-4 : 1e-4;
}

double Scenario::video_frame_interval() const {
  const double raw = video_speedup / video_fps, period = drive_period();
  if (!video_whole_periods || !(period > 0)) return raw;
  return std::max(1.0, std::round(raw / period)) * period;
}

Model Scenario::model() const {
  Model m;
  m.Lx = Lx;
  m.Ly = Ly;
  m.drive = TrayDrive{amplitude, frequency};
  m.kn = kn;
  m.restitution = restitution;
  m.Gamma = Gamma;
  m.noise_distribution =
      noise_distribution == "uniform" ? NoiseDistribution::Uniform : NoiseDistribution::Gaussian;
  m.dt = backend_dt();
  m.seed = seed;
  m.species[0] = {big.mass, big.drag};
  m.species[1] = {small.mass, small.drag};
  return m;
}

std::string Scenario::to_toml() const {
  std::ostringstream os;
  os << "# Resolved scenario (every default filled in) of " << comment_text(source) << "\n";
  if (!overrides.empty()) {
    os << "# Overrides applied (their values are filled in below):";
    for (const std::string& item : overrides) os << " --set " << comment_text(item);
    os << "\n";
  }
  os << "# Units: cgs (cm, g, s).\n";
  std::string section;
  Scenario copy = *this;
  for (const Key& k : schema()) {
    const std::string p = k.path;
    const std::string sec = table_prefix(p);
    const std::string name = p.substr(sec.size());
    std::string value;
    std::visit(
        [&](auto ref) {
          using R = decltype(ref);
          auto& v = ref(copy);
          if constexpr (std::is_same_v<R, RealRef>) value = format_real(v);
          else if constexpr (std::is_same_v<R, OptRealRef>) value = v ? format_real(*v) : "";
          else if constexpr (std::is_same_v<R, OptIntRef>) value = v ? std::to_string(*v) : "";
          else if constexpr (std::is_same_v<R, StrRef>) value = format_string(v);
          else if constexpr (std::is_same_v<R, BoolRef>) value = v ? "true" : "false";
          else if constexpr (std::is_same_v<R, RealListRef>) {
            value = "[";
            for (std::size_t i = 0; i < v.size(); ++i) value += (i ? ", " : "") + format_real(v[i]);
            value += "]";
          }
          else value = std::to_string(v);
        },
        k.ref);
    if (value.empty()) continue;  // an alternative that was not given
    if (sec != section) {
      section = sec;
      os << "\n[" << sec.substr(0, sec.size() - 1) << "]\n";
    }
    os << name << " = " << value << "  # " << k.doc << "\n";
  }
  return os.str();
}

Scenario parse_scenario(const std::string& text, const std::string& name,
                        const std::vector<std::string>& overrides,
                        std::vector<std::string>* warnings, bool check_files) {
  toml::table t;
  try {
    t = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(name + ":" + std::to_string(e.source().begin.line) + ": " +
                        std::string(e.description()));
  }
  Scenario s = defaults();
  s.source = name;
  walk(s, t, "", Context{name, true});
  // Overrides are checked one by one, so the message names the --set.
  for (const std::string& item : overrides) {
    toml::table one;
    apply_override(one, item);
    walk(s, one, "", Context{"--set " + item, false});
    // A count given on the command line replaces an area fraction and back.
    const std::string key = item.substr(0, item.find('='));
    if (key == "species.big.count") s.big.area_fraction.reset();
    if (key == "species.big.area_fraction") s.big.count.reset();
    if (key == "species.small.count") s.small.area_fraction.reset();
    if (key == "species.small.area_fraction") s.small.count.reset();
  }
  resolve_defaults(s);
  s.overrides = overrides;
  if (!overrides.empty()) {
    s.with_overrides = " with";
    for (const std::string& item : overrides) s.with_overrides += " --set " + item;
  }
  try {
    if (check_files) resolve_init_file(s, warnings);
    check_consistency(s, warnings);
  } catch (const ScenarioError& e) {
    throw ScenarioCombinationError(e.what());
  }
  return s;
}

Scenario load_scenario(const std::string& file, const std::vector<std::string>& overrides,
                       std::vector<std::string>* warnings, bool check_files) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw ScenarioError(file + ": is a folder, not a scenario file (a run folder's scenario is " +
                        (std::filesystem::path(file) / "scenario.toml").string() + ")");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError(file + ": cannot open scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scenario(ss.str(), file, overrides, warnings, check_files);
}

}  // namespace trayseg
