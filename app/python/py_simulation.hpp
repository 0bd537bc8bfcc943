// trayseg.Simulation: a run of a scenario driven from Python, built and
// checked as `trayseg run` builds its run (session.hpp), advanced through
// the driver's Simulation with the GIL released, in pieces of about 0.2 s
// of wall time that end on the guard's grid of steps; between pieces the
// GIL is taken back briefly for the progress line and Ctrl-C.
#pragma once

#include "app/python/session.hpp"

#include <pybind11/pybind11.h>

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace trayseg::python {

namespace py = pybind11;

class PySimulation {
 public:
  PySimulation(Session s, bool progress);

  // Advances to `target` (steps); raises SimulationError on a guard stop or
  // an error (back at the last good state), KeyboardInterrupt on Ctrl-C
  // (at the end of the piece running then).
  void advance_until(std::uint64_t target, std::optional<bool> progress);

  Session& session() { return ss_; }
  const Session& session() const { return ss_; }
  Simulation& sim() { return *ss_.sim; }
  const Simulation& sim() const { return *ss_.sim; }

  // One thread at a time: the lock of a method that reads or changes the run.
  std::unique_lock<std::mutex> lock(const char* what);

  bool progress = true;  // the default of advance(): a progress line on sys.stderr
  std::unique_ptr<DumpRecorder> dump;

  static constexpr double kPieceSeconds = 0.2;  // wall time aimed at between two looks at Ctrl-C (s)

 private:
  [[noreturn]] void raise_stopped(const Outcome& r);

  Session ss_;
  std::mutex busy_;
  std::uint64_t grid_ = 1;   // the Simulation's guard interval (steps)
  std::uint64_t piece_ = 1;  // steps of the next piece (steps)
};

// The Python type raised on a guard stop (trayseg.SimulationError).
void set_simulation_error(py::handle type);
// trayseg.Simulation and trayseg.Model (py_bind_simulation.cpp).
void bind_simulation(py::module_& m);
// The `set=` argument: a mapping {key: value} or a list of "key=value"
// strings, as --set items ("run.dt=2.5e-05"). Values: bool -> true/false,
// int, float (repr, the shortest text that reads back exactly), str
// (verbatim, as on the command line), list/tuple of those -> [a, b].
std::vector<std::string> overrides_of(const py::handle& set);

}  // namespace trayseg::python
