#include "app/setup/scenario_checks.hpp"

#include "physics/model/contact_law.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace trayseg {
namespace {

// The paper's stripes point (Phi_s, Phi_b) = (0.34, 0.30), as
// scenarios/stripes.toml: the area fractions of a species given neither
// area_fraction nor count (1), so that an empty scenario runs that scene.
constexpr double kDefaultAreaFractionBig = 0.30, kDefaultAreaFractionSmall = 0.34;

// The series interval not given (NaN): one drive period, or 0.1 s undriven.
void resolve_sampling(Scenario& s) {
  if (std::isnan(s.series_interval)) s.series_interval = s.drive_period() > 0 ? s.drive_period() : 0.1;
}

bool whole(double x) { return std::abs(x - std::round(x)) <= 1e-9 * x; }

// Warns when a sampling interval of a driven scene is not a whole number of
// drive periods (to 1e-9 relative; a whole number of samples per period is
// fine too): its samples see the drive at phases that repeat only every
// few samples, which aliases whatever follows the drive (kT, the wall
// pressure, the tray's position in a frame) into a slow cycle.
void warn_aliasing(const Scenario& s, std::vector<std::string>* warnings) {
  const double period = s.drive_period();
  if (!warnings || !(period > 0)) return;
  for (auto [key, v] : {std::pair{"run.series_interval", s.series_interval},
                        std::pair{"run.dump_interval", s.dump_interval}}) {
    const double r = v / period;  // periods per sample
    if (whole(r) || (r < 1 && whole(1 / r))) continue;
    int cycle = 0;  // samples until the phase repeats
    for (int q = 2; q <= 1000 && !cycle; ++q)
      if (whole(q * r)) cycle = q;
    const double n = r >= 1 ? std::round(r) : std::round(1 / r);  // periods per sample, or samples per period
    const std::string use = r >= 1 ? toml_number(n * period) + " (" + short_number(n) + (n == 1 ? " period)" : " periods)")
                                   : toml_number(period / n) + " (" + short_number(n) + " samples per period)";
    warnings->push_back(
        std::string(key) + " = " + toml_number(v) + " s is " + short_number(r) +
        " drive periods (1/tray.frequency = " + short_number(period) + " s): its samples see the drive at " +
        (cycle ? std::to_string(cycle) + " phases in turn, so what follows the drive cycles every " +
                     std::to_string(cycle) + " samples (" + short_number(cycle * v) + " s)"
               : std::string("ever-changing phases, so what follows the drive drifts from sample to sample")) +
        "; use a whole number of periods, e.g. " + key + " = " + use);
  }
}

void default_area_fractions(Scenario& s) {
  if (s.init_kind == "file") return;  // the dump gives the discs
  if (!s.big.area_fraction && !s.big.count) s.big.area_fraction = kDefaultAreaFractionBig;
  if (!s.small.area_fraction && !s.small.count) s.small.area_fraction = kDefaultAreaFractionSmall;
}

void check_species(const Scenario& s, const SpeciesSpec& sp, const std::string& name,
                   const std::string& where) {
  const std::string key = "species." + name;
  if (sp.area_fraction && sp.count)
    throw ScenarioError(where + ": [" + key + "]: give exactly one of area_fraction or count (both are set)");
  // With a dump the dump gives the discs; an area fraction or count, if
  // given, is checked against it when it is read (initial_state.cpp).
  if (s.init_kind == "file") return;
  if (sp.diameter_sd * 3 >= sp.diameter)
    throw ScenarioError(where + ": key '" + key + ".diameter_sd' = " + toml_number(sp.diameter_sd) +
                        ": must be below diameter / 3 = " + toml_number(sp.diameter / 3) +
                        " cm, so that every drawn diameter is positive");
}

// The backend's own step as a message names it: "key 'run.dt' = 6e-6".
std::string step_text(const Scenario& s) {
  if (s.backend != "box2d") return "key 'run.dt' = " + toml_number(s.dt);
  if (s.box2d_dt > 0) return "key 'box2d.dt' = " + toml_number(s.box2d_dt);
  return "key 'box2d.dt' = 0 (the automatic Box2D step, " + toml_number(s.backend_dt()) +
         " s from the total area fraction)";
}

// The time step of the selected backend (run.dt, or box2d.dt / the automatic
// Box2D step) against what it must resolve, most basic first: the stiffest
// contact (reference only: Box2D resolves contacts as hard constraints),
// the drive, and a step count that a run can finish.
void check_time_step(const Scenario& s, std::vector<std::string>* warnings) {
  const std::string w = s.where();
  const double step = s.backend_dt();
  const std::string key = s.backend == "box2d" ? "box2d.dt" : "run.dt";
  if (s.backend == "reference") {
    const ContactLimits lim = contact_limits(s.model());
    const double tc_min = lim.min_contact_time;
    if (s.dt > lim.stability_limit)
      throw ScenarioError(w + ": key 'run.dt' = " + toml_number(s.dt) + ": above the stability limit " +
                          limit_number(lim.stability_limit) + " s of the stiffest contact (" + lim.stiffest +
                          "); use at most t_c/20 = " + limit_number(tc_min / 20) + " s");
    if (s.dt > tc_min / 20 && warnings)
      warnings->push_back("run.dt = " + toml_number(s.dt) + " s is above t_c/20 = " + limit_number(tc_min / 20) +
                          " s of the fastest contact: collisions are resolved with fewer than 20 steps and e, t_c "
                          "lose accuracy");
  }
  if (s.amplitude > 0 && s.frequency > 0) {
    const double period = 1 / s.frequency;
    if (period / step < kMinStepsPerPeriod)
      throw ScenarioError(w + ": " + step_text(s) + ": does not resolve the drive: its period 1/tray.frequency = " +
                          short_number(period) + " s is " + short_number(period / step) + " steps; at least " +
                          std::to_string(int(kMinStepsPerPeriod)) + " are needed: use " + key + " <= " +
                          limit_number(period / kMinStepsPerPeriod) + " s (or a lower tray.frequency)");
  }
  const double steps = s.duration / step;
  if (!(steps <= kMaxSteps))
    throw ScenarioError(w + ": " + step_text(s) + ": run.duration = " + toml_number(s.duration) + " s is " +
                        short_number(steps) + " steps of it; a run can do at most " + short_number(kMaxSteps) +
                        " (more than a day even for two discs): use a larger " + key + " or a shorter run.duration");
}

}  // namespace

void resolve_defaults(Scenario& s) {
  default_area_fractions(s);
  resolve_sampling(s);
}

// init.file: an absolute path as it is; a relative one is looked up in the
// scenario file's folder first (as a compiler finds an include), then in
// the working directory (so "runs/stripes" in scenarios/ still finds the
// run folder the README's first command makes from the project root). The
// path found is stored absolute, so that the resolved scenario runs again
// from anywhere. Throws ScenarioError naming every path tried.
void resolve_init_file(Scenario& s, std::vector<std::string>* warnings) {
  namespace fs = std::filesystem;
  if (s.init_kind != "file" || s.init_file.empty()) return;
  // The dump a candidate stands for: itself, or a run folder's dump.lammpstrj.
  auto dump_of = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_directory(p, ec) ? p / "dump.lammpstrj" : p;
  };
  auto usable = [&](const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(dump_of(p), ec);
  };
  const fs::path given = s.init_file;
  const fs::path folder = fs::path(s.source).parent_path();
  std::vector<std::pair<fs::path, std::string>> tried;  // candidate, what it is relative to
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  if (given.is_absolute()) {
    tried.push_back({given, ""});
  } else {
    if (!folder.empty() && !fs::equivalent(folder, cwd, ec))
      tried.push_back({folder / given, "relative to the scenario's folder"});
    tried.push_back({given, "relative to the working directory " + cwd.string()});
  }
  for (std::size_t i = 0; i < tried.size(); ++i) {
    if (!usable(tried[i].first)) continue;
    const fs::path found = fs::absolute(tried[i].first, ec).lexically_normal();
    if (warnings && i == 0 && tried.size() > 1 && usable(tried[1].first) &&
        fs::absolute(tried[1].first, ec).lexically_normal() != found)
      warnings->push_back("init.file = \"" + s.init_file + "\": found in the scenario's folder (" +
                          found.string() + ") and in the working directory (" + tried[1].first.string() +
                          "); the scenario's folder is used");
    s.init_file = found.string();
    return;
  }
  std::string list;
  for (std::size_t i = 0; i < tried.size(); ++i) {
    const fs::path d = dump_of(tried[i].first);
    list += (i == 0 ? "" : i + 1 == tried.size() ? " and " : ", ") + d.string() +
            (tried[i].second.empty() ? "" : " (" + tried[i].second + ")");
  }
  throw ScenarioError(s.where() + ": key 'init.file' = \"" + s.init_file + "\": no such dump file or run folder; tried " +
                      list);
}

void check_consistency(const Scenario& s, std::vector<std::string>* warnings) {
  const std::string w = s.where();  // the values may be the file's or the overrides'
  check_species(s, s.big, "big", w);
  check_species(s, s.small, "small", w);
  if (s.init_kind == "file") {
    if (s.init_file.empty())
      throw ScenarioError(w + ": key 'init.file': required with init.kind = \"file\" (a dump file "
                          "or a run folder)");
  } else if (!s.init_file.empty()) {
    throw ScenarioError(w + ": key 'init.file': only used with init.kind = \"file\"");
  }
  if (s.init_frame < -1)
    throw ScenarioError(w + ": key 'init.frame' = " + std::to_string(s.init_frame) +
                        ": must be >= 0, or -1 for the last frame");
  // The time step first: a step that cannot work is its fault, not that of
  // the intervals measured in it.
  check_time_step(s, warnings);
  const double step = s.backend_dt();
  const std::string step_key = s.backend == "box2d" ? "the Box2D time step" : "run.dt";
  for (auto [key, v] : {std::pair{"run.duration", s.duration},
                        std::pair{"run.dump_interval", s.dump_interval},
                        std::pair{"run.series_interval", s.series_interval}})
    if (v < step)
      throw ScenarioError(w + ": key '" + key + "' = " + toml_number(v) + ": must be at least " +
                          step_key + " = " + toml_number(step) + " s");
    else if (!(v / step <= kMaxSteps))  // longer than the run is fine, beyond a step count is not
      throw ScenarioError(w + ": key '" + key + "' = " + toml_number(v) + ": is " + short_number(v / step) +
                          " steps of " + step_key + " = " + toml_number(step) + " s; at most " +
                          short_number(kMaxSteps));
  if (s.video_frame_interval() < step)
    throw ScenarioError(w + ": keys 'video.speedup' / 'video.fps': a frame every " +
                        toml_number(s.video_frame_interval()) + " s of simulated time is less than " +
                        step_key + " = " + toml_number(step) + " s");
  if (!(s.video_frame_interval() / step <= kMaxSteps))
    throw ScenarioError(w + ": keys 'video.speedup' / 'video.fps': a frame every " +
                        toml_number(s.video_frame_interval()) + " s of simulated time is " +
                        short_number(s.video_frame_interval() / step) + " steps of " + step_key + "; at most " +
                        short_number(kMaxSteps));
  for (double t : s.video_snapshots)
    if (!(t / step <= kMaxSteps))
      throw ScenarioError(w + ": key 'video.snapshots': " + toml_number(t) + " s is " + short_number(t / step) +
                          " steps of " + step_key + "; at most " + short_number(kMaxSteps));
  warn_aliasing(s, warnings);
  for (double t : s.video_snapshots)
    if (t > s.duration && warnings)
      warnings->push_back("video.snapshots: " + toml_number(t) + " s is after the end of the run (" +
                          toml_number(s.duration) + " s); no snapshot will be taken then");
  const double dmax = std::max(s.big.diameter + 3 * s.big.diameter_sd,
                               s.small.diameter + 3 * s.small.diameter_sd);
  if (s.Lx < 4 * dmax)
    throw ScenarioError(w + ": key 'tray.Lx' = " + toml_number(s.Lx) +
                        ": must be at least 4 largest diameters (" + short_number(4 * dmax) + " cm)");
  if (s.Ly < 2 * dmax)
    throw ScenarioError(w + ": key 'tray.Ly' = " + toml_number(s.Ly) +
                        ": must be at least 2 largest diameters (" + short_number(2 * dmax) + " cm)");
  // Area fraction: "mixed" reaches 0.88; layers hold each species in half the tray.
  if (s.init_kind != "file") {
    const double fb = s.big.nominal_area_fraction(s.Lx, s.Ly);
    const double fs = s.small.nominal_area_fraction(s.Lx, s.Ly);
    const double limit = 0.88;
    if (s.init_kind == "mixed" && fb + fs > limit)
      throw ScenarioError(w + ": keys 'species.big' and 'species.small': total area fraction " +
                          short_number(fb + fs) + " cannot be packed as a mixed state; at most " +
                          toml_number(limit));
    if (s.init_kind == "layers" && std::max(fb, fs) * 2 > limit)
      throw ScenarioError(w + ": init.kind = \"layers\": a species at area fraction " +
                          short_number(std::max(fb, fs)) + " fills its half of the tray to " +
                          short_number(2 * std::max(fb, fs)) + "; at most " + toml_number(limit));
  }
}


}  // namespace trayseg
