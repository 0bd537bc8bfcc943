#include "app/python/session.hpp"

#include "app/driver/backend_factory.hpp"
#include "app/driver/guard.hpp"
#include "app/io/dump.hpp"
#include "app/setup/initial_state.hpp"
#include "app/util/format.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace trayseg::python {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

std::string num(double v) { return exact_number(v); }

// A custom state the guard refuses (the CLI's refuse_initial_state names
// the scenario's packing or init.file; here the caller gave the state).
[[noreturn]] void refuse_custom(const DiscState& init, const std::string& backend, GuardTrip t) {
  t.cause = "the state given to Simulation(state=...) holds it; move or slow that disc";
  throw std::invalid_argument("state: the initial state is refused: " + describe(t, init, 0, 0.0, backend));
}

}  // namespace

SimulationOptions simulation_options(const Scenario& s) {
  SimulationOptions o;
  o.guard = guard_limits(s.init_max_overlap);
  return o;
}

void check_custom_state(const DiscState& d, const Model& m) {
  const std::size_t n = d.x.size();
  if (n == 0) throw std::invalid_argument("state: no discs (the arrays are empty)");
  auto same = [&](const char* name, std::size_t k) {
    if (k != n)
      throw std::invalid_argument(std::string("state: '") + name + "' has " + std::to_string(k) + " entries, 'x' has " +
                                  std::to_string(n) + "; every array needs one entry per disc");
  };
  same("y", d.y.size());
  same("vx", d.vx.size());
  same("vy", d.vy.size());
  same("diameter", d.diameter.size());
  same("species", d.species.size());
  same("fixed", d.fixed.size());
  auto at = [](const char* name, std::size_t i, const std::string& v) {
    return std::string("state['") + name + "'][" + std::to_string(i) + "] = " + v + ": ";
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(d.x[i])) throw std::invalid_argument(at("x", i, num(d.x[i])) + "not finite (cm)");
    if (!std::isfinite(d.y[i])) throw std::invalid_argument(at("y", i, num(d.y[i])) + "not finite (cm)");
    if (!(d.x[i] >= 0 && d.x[i] < m.Lx))
      throw std::invalid_argument(at("x", i, num(d.x[i])) + "outside the tray; x must lie in [0, Lx) = [0, " +
                                  num(m.Lx) + ") cm (x is periodic: wrap it with x % Lx)");
    if (!(d.y[i] >= 0 && d.y[i] <= m.Ly))
      throw std::invalid_argument(at("y", i, num(d.y[i])) + "outside the tray; y must lie in [0, Ly] = [0, " +
                                  num(m.Ly) + "] cm (the walls)");
    if (!std::isfinite(d.vx[i])) throw std::invalid_argument(at("vx", i, num(d.vx[i])) + "not finite (cm/s)");
    if (!std::isfinite(d.vy[i])) throw std::invalid_argument(at("vy", i, num(d.vy[i])) + "not finite (cm/s)");
    if (!(d.diameter[i] > 0 && std::isfinite(d.diameter[i])))
      throw std::invalid_argument(at("diameter", i, num(d.diameter[i])) + "must be positive and finite (cm)");
    if (d.species[i] > 1)
      throw std::invalid_argument(at("species", i, std::to_string(d.species[i])) + "must be 0 (big) or 1 (small)");
    if (d.fixed[i] > 1)
      throw std::invalid_argument(at("fixed", i, std::to_string(d.fixed[i])) + "must be 0 or 1 (or a bool)");
  }
}

void keep_good(Session& s) {
  s.good = s.sim->backend().save();
  s.good_step = s.sim->step();
}

void restore_good(Session& s) {
  s.sim->backend().restore(s.good);
  s.sim->read_state();
}

Session open_scenario(const std::string& file, const std::vector<std::string>& overrides, int threads,
                      const DiscState* custom, std::vector<std::string>* warnings) {
  Session ss;
  ss.scenario = load_scenario(file, overrides, warnings);
  const Scenario& s = ss.scenario;
  const std::string name = s.backend;
  const GuardLimits limits = guard_limits(s.init_max_overlap);
  const auto t0 = Clock::now();
  if (custom) {
    check_custom_state(*custom, s.model());
    ss.init = *custom;
    if (const auto t = check_state(ss.init, s.model(), name, limits)) refuse_custom(ss.init, name, *t);
  } else {
    ss.init = build_initial_state(s);
    check_initial_state(s, ss.init, name);
  }
  std::unique_ptr<Backend> backend = make_backend(s, ss.init, resolve_threads(threads));
  const double overlap = backend->take_diagnostics().max_overlap;
  if (const auto t = check_overlap(ss.init, backend->model(), name, overlap, limits)) {
    if (custom) refuse_custom(ss.init, name, *t);
    refuse_initial_state(s, ss.init, name, *t);
  }
  ss.init_wall = std::chrono::duration<double>(Clock::now() - t0).count();
  ss.scenario_toml = s.to_toml();
  ss.sim = std::make_unique<Simulation>(std::move(backend), simulation_options(s));
  const Outcome r = ss.sim->start();  // as the run's first frame; the checks above passed it already
  if (!r.ok()) throw std::runtime_error(r.message);
  keep_good(ss);
  return ss;
}

Session open_checkpoint(const fs::path& file, int threads) {
  const std::string where = file.string();
  Checkpoint c = read_checkpoint(file);
  Session ss;
  std::unique_ptr<Backend> backend;
  try {
    std::vector<std::string> warnings;  // the run that wrote it showed them
    ss.scenario = parse_scenario(c.scenario_toml, c.scenario_source, {}, &warnings, /*check_files=*/false);
    backend = make_backend(ss.scenario, c.init, resolve_threads(threads));
  } catch (const ScenarioError& e) {
    throw CheckpointError(where + ": " + e.what());
  }
  if (backend->name() != c.backend)
    throw CheckpointError(where + ": holds a state of the " + c.backend + " backend, the scenario selects " +
                          backend->name());
  try {
    backend->restore(c.backend_state);
  } catch (const std::exception& e) {
    throw CheckpointError(where + ": the backend refuses its state: " + e.what());
  }
  {
    // Runs only write checkpoints of states that passed the guard.
    DiscState st;
    backend->read_state(st);
    if (const auto trip =
            check_state(st, backend->model(), backend->name(), guard_limits(ss.scenario.init_max_overlap)))
      throw CheckpointError(where + ": its state fails the guard: " +
                            describe(*trip, st, backend->step_count(), backend->time(), backend->name()));
  }
  ss.scenario_toml = c.scenario_toml;
  ss.init = std::move(c.init);
  ss.wall_before = c.wall_time;
  ss.init_wall = c.init_wall_time;
  ss.parts = c.parts + 1;
  ss.sim = std::make_unique<Simulation>(std::move(backend), simulation_options(ss.scenario));
  keep_good(ss);
  return ss;
}

Checkpoint checkpoint_of(const Session& ss) {
  const Simulation& sim = *ss.sim;
  Checkpoint c;
  c.program_version = trayseg_version();
  c.scenario_source = ss.scenario.source;
  c.scenario_toml = ss.scenario_toml;
  c.backend = sim.backend().name();
  c.step = sim.step();
  c.time = double(c.step) * sim.model().dt;
  c.init = ss.init;
  c.backend_state = sim.backend().save();
  c.wall_time = ss.wall_before + sim.wall_seconds();
  c.init_wall_time = ss.init_wall;
  c.parts = ss.parts;
  c.video = false;
  return c;
}

void write_checkpoint_file(const fs::path& file, const Checkpoint& c) {
  const std::vector<std::uint8_t> bytes = encode_checkpoint(c);
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp.string() + ": cannot create");
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    out.close();
    if (!out) throw std::runtime_error(tmp.string() + ": write failed (disk full?)");
  }
  sync_file(tmp);
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    fs::remove(tmp);
    throw std::runtime_error(file.string() + ": cannot write (" + ec.message() + ")");
  }
}

DumpRecorder::DumpRecorder(const fs::path& file, const Model& m, Cadence c, bool append)
    : path_(file), m_(m), cadence_(c) {
  out_.open(file, std::ios::binary | (append ? std::ios::app : std::ios::trunc));
  if (!out_) throw std::runtime_error(file.string() + (append ? ": cannot open for appending" : ": cannot create"));
}

void DumpRecorder::write(double time, std::uint64_t step, const DiscState& s) {
  out_ << dump_frame_text(time, step, m_.Lx, m_.Ly, s);
  out_.flush();
  if (!out_) throw std::runtime_error(path_.string() + ": write failed (disk full?)");
}

}  // namespace trayseg::python
