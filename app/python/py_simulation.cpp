#include "app/python/py_simulation.hpp"

#include "app/python/py_state.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace trayseg::python {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

py::handle g_simulation_error;  // set by bind_simulation; a strong reference kept for good

// The CLI's progress line (app/driver/progress.hpp: the same text and the
// same pace, redrawn in place on a terminal, a line every 5 s otherwise),
// written to sys.stderr so that a notebook shows it.
class ProgressLine {
 public:
  ProgressLine(bool enabled, double t_start, double total) : enabled_(enabled), t_start_(t_start), total_(total) {
    if (!enabled_) return;
    err_ = py::module_::import("sys").attr("stderr");
    if (err_.is_none()) {
      enabled_ = false;
      return;
    }
    try {
      tty_ = err_.attr("isatty")().cast<bool>();
    } catch (const py::error_already_set&) {
      tty_ = false;
    }
  }
  void update(double t, double wall, double particle_steps) {
    if (!enabled_) return;
    const double every = tty_ ? 0.2 : 5.0;  // seconds of wall time between prints
    if (wall - last_ < every) return;
    last_ = wall;
    print(t, wall, particle_steps, false);
  }
  void finish(double t, double wall, double particle_steps) {
    if (enabled_) print(t, wall, particle_steps, true);
  }

 private:
  void print(double t, double wall, double ps, bool last) {
    const double frac = total_ > 0 ? t / total_ : 1;
    const double done = total_ > t_start_ ? (t - t_start_) / (total_ - t_start_) : 1;
    const double eta = done > 0 ? std::max(0.0, wall * (1 - done) / done) : 0;
    char buf[200];
    std::snprintf(buf, sizeof buf, "%st = %.3f / %.3f s  %5.1f%%  ETA %.0f s  %.3g particle-steps/s%s",
                  tty_ ? "\r" : "", t, total_, 100 * frac, eta, wall > 0 ? ps / wall : 0.0,
                  tty_ ? (last ? "\n" : "   ") : "\n");
    err_.attr("write")(buf);
    err_.attr("flush")();
  }
  bool enabled_, tty_ = false;
  double t_start_, total_;  // (s)
  double last_ = -1e300;    // wall time of the last print (s)
  py::object err_;
};

std::string value_text(const py::handle& v, const std::string& key) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) return py::repr(v).cast<std::string>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string s = "[";
    bool first = true;
    for (const py::handle item : v) {
      s += (first ? "" : ", ") + value_text(item, key);
      first = false;
    }
    return s + "]";
  }
  throw py::type_error("set['" + key + "']: type " + py::str(py::type::of(v).attr("__name__")).cast<std::string>() +
                       "; expected a bool, int, float, str or a list of them (the text of --set " + key + "=...)");
}

}  // namespace

std::vector<std::string> overrides_of(const py::handle& set) {
  std::vector<std::string> out;
  if (set.is_none()) return out;
  if (py::isinstance<py::str>(set))
    throw py::type_error("set: a str; expected a dict {key: value} or a list of \"key=value\" strings");
  if (PyMapping_Check(set.ptr()) && py::hasattr(set, "items")) {
    for (const py::handle kv : set.attr("items")()) {
      const py::tuple item = py::reinterpret_borrow<py::tuple>(kv);
      if (!py::isinstance<py::str>(item[0]))
        throw py::type_error("set: keys must be str (\"run.dt\"), not " +
                             py::str(py::type::of(item[0]).attr("__name__")).cast<std::string>());
      const std::string key = item[0].cast<std::string>();
      out.push_back(key + "=" + value_text(item[1], key));
    }
    return out;
  }
  for (const py::handle item : set) {
    if (!py::isinstance<py::str>(item))
      throw py::type_error("set: a list must hold \"key=value\" strings, not " +
                           py::str(py::type::of(item).attr("__name__")).cast<std::string>());
    out.push_back(item.cast<std::string>());
  }
  return out;
}

PySimulation::PySimulation(Session s, bool show_progress) : progress(show_progress), ss_(std::move(s)) {
  // The Simulation's guard grid (SimulationOptions::guard_every = 0): pieces
  // end on it, so a blow-up is found at the step `trayseg run` finds it.
  grid_ = std::max(kGuardMinSteps, steps_of(kGuardInterval, sim().model().dt));
  piece_ = grid_;
}

std::unique_lock<std::mutex> PySimulation::lock(const char* what) {
  std::unique_lock<std::mutex> l(busy_, std::try_to_lock);
  if (!l.owns_lock())
    throw std::runtime_error(std::string("Simulation.") + what +
                             ": the simulation is busy in another thread (advancing); use one Simulation from one "
                             "thread at a time");
  return l;
}

void PySimulation::advance_until(std::uint64_t target, std::optional<bool> show) {
  const auto held = lock("advance");
  Simulation& s = sim();
  if (target <= s.step()) return;
  const double dt = s.model().dt;
  ProgressLine line(show.value_or(progress), s.time(), double(target) * dt);
  const std::uint64_t start = s.step();
  const double n = double(s.state().size());
  const Clock::time_point t0 = Clock::now();
  auto particle_steps = [&] { return double(s.step() - start) * n; };
  while (s.step() < target) {
    const std::uint64_t next = std::min(target, (s.step() + piece_ + grid_ - 1) / grid_ * grid_);
    Outcome r;
    {
      py::gil_scoped_release nogil;
      const std::uint64_t from = s.step();
      const Clock::time_point c0 = Clock::now();
      r = s.run_until(next);
      const double wall = std::max(seconds_since(c0), 1e-4);
      piece_ = std::max(grid_, std::uint64_t(double(s.step() - from) * kPieceSeconds / wall));
      // The end of every piece passed the guard (run_until checks at its target).
      if (r.ok()) keep_good(ss_);
    }
    if (!r.ok()) {
      line.finish(s.time(), seconds_since(t0), particle_steps());
      raise_stopped(r);
    }
    line.update(s.time(), seconds_since(t0), particle_steps());
    if (PyErr_CheckSignals() != 0) {  // Ctrl-C: KeyboardInterrupt, at a state that passed the guard
      line.finish(s.time(), seconds_since(t0), particle_steps());
      throw py::error_already_set();
    }
  }
  line.finish(s.time(), seconds_since(t0), particle_steps());
}

void PySimulation::raise_stopped(const Outcome& r) {
  py::object refused = py::none();
  if (r.status == Outcome::Status::Stopped) {
    PyState st;
    st.d = sim().state();
    st.time = r.time;
    st.step = r.step;
    st.Lx = sim().model().Lx;
    st.Ly = sim().model().Ly;
    refused = py::cast(std::move(st));
  }
  restore_good(ss_);
  py::object e = g_simulation_error(r.message);
  e.attr("status") = r.status == Outcome::Status::Stopped ? "stopped" : "error";
  e.attr("step") = r.step;
  e.attr("time") = r.time;
  e.attr("disc") = r.trip ? py::cast(r.trip->disc) : py::none();
  e.attr("what") = r.trip ? r.trip->what : r.message;
  e.attr("cause") = r.trip ? py::cast(r.trip->cause) : py::none();
  e.attr("state") = refused;
  e.attr("back_at_step") = ss_.good_step;
  PyErr_SetObject(g_simulation_error.ptr(), e.ptr());
  throw py::error_already_set();
}

void set_simulation_error(py::handle type) { g_simulation_error = type.inc_ref(); }

}  // namespace trayseg::python
