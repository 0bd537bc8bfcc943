// The Python module `trayseg` (pybind11): Simulation, State, Model,
// analyze, and the exceptions.
#include "app/io/checkpoint.hpp"
#include "app/io/scenario.hpp"
#include "app/python/py_analysis.hpp"
#include "app/python/py_simulation.hpp"
#include "app/python/py_state.hpp"

#include <pybind11/pybind11.h>

namespace py = pybind11;

PYBIND11_MODULE(trayseg, m) {
  m.doc() = R"doc(
trayseg: granular mixtures on a horizontally oscillating tray, driven from
Python with numpy arrays in and out. The same scenarios, backends, failure
guard and bits as the trayseg command line (`trayseg run`).

    import trayseg
    sim = trayseg.Simulation("scenarios/stripes.toml",
                             set={"run.dt": 2.5e-5, "run.seed": 3}, threads=2)
    sim.advance(10.0)                   # simulated seconds
    st = sim.state()                    # State: x, y, vx, vy, diameter, species
    a = trayseg.analyze(st, sim.model)  # order parameter, S(k_x), g(r), ...
    img = sim.render()                  # H x W x 3 uint8 RGB video frame
    sim.save_checkpoint("run.ckpt")
    sim2 = trayseg.Simulation.resume("run.ckpt")

Units: cgs (cm, g, s). Exceptions: ScenarioError (ValueError; the CLI's
message for a refused scenario), ScenarioCombinationError (its subclass:
valid keys that do not go together), CheckpointError (ValueError),
SimulationError (RuntimeError: a guard stop). Warnings: ScenarioWarning.)doc";
  m.attr("__version__") = trayseg::trayseg_version();

  // Translators are tried latest first: the subclass after its base.
  const auto& scenario_error = py::register_exception<trayseg::ScenarioError>(m, "ScenarioError", PyExc_ValueError);
  scenario_error.doc() =
      "A refused scenario (a ValueError): the message names the file or --set item, the key, the value and what "
      "is allowed, as `trayseg run` prints it after \"error: \".";
  py::register_exception<trayseg::ScenarioCombinationError>(m, "ScenarioCombinationError", scenario_error.ptr())
      .doc() = "A ScenarioError of keys valid one by one but not together (an area fraction that cannot be packed, "
               "a dt above the stability limit of the stiffness).";
  py::register_exception<trayseg::CheckpointError>(m, "CheckpointError", PyExc_ValueError).doc() =
      "A refused checkpoint (a ValueError), with the message of `trayseg resume`.";
  py::object simulation_error = py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc("trayseg.SimulationError",
                                "The failure guard stopped the run, or the run stopped on an error (a "
                                "RuntimeError). str(e) is the message `trayseg run` prints after \"error: \". "
                                "Attributes: status ('stopped' or 'error'), step, time (s), disc (index, or "
                                "None), what, cause, state (the refused trayseg.State, or None), back_at_step "
                                "(the step the simulation was put back at: the last state that passed the guard).",
                                PyExc_RuntimeError, nullptr));
  m.attr("SimulationError") = simulation_error;
  trayseg::python::set_simulation_error(simulation_error);
  m.attr("ScenarioWarning") = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "trayseg.ScenarioWarning", "A valid but questionable scenario value (`trayseg run` prints it as \"warning: \").",
      PyExc_UserWarning, nullptr));

  trayseg::python::bind_state(m);
  trayseg::python::bind_simulation(m);
  trayseg::python::bind_analysis(m);
}
