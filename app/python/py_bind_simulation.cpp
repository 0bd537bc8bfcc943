// The Python face of trayseg.Simulation and trayseg.Model: arguments,
// docstrings (with units), and the calls into py_simulation.cpp and
// session.cpp.
#include "app/driver/run_observers.hpp"
#include "app/python/py_simulation.hpp"
#include "app/python/py_state.hpp"
#include "render/renderer.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstring>

namespace trayseg::python {

namespace fs = std::filesystem;

namespace {

void check_threads(int threads) {
  if (threads < 0)
    throw std::invalid_argument("threads = " + std::to_string(threads) + ": must be >= 0 (0 = all cores)");
}

void warn_all(const std::vector<std::string>& warnings) {
  if (warnings.empty()) return;
  const py::object category = py::module_::import("trayseg").attr("ScenarioWarning");
  for (const std::string& w : warnings) py::module_::import("warnings").attr("warn")(w, category, 3);
}

PyState snapshot(const Simulation& sim) {
  PyState st;
  st.d = sim.state();
  st.step = sim.step();
  st.time = sim.time();
  st.Lx = sim.model().Lx;
  st.Ly = sim.model().Ly;
  return st;
}

std::uint64_t steps_checked(const Simulation& sim, double seconds, const char* name) {
  if (!(seconds >= 0) || !std::isfinite(seconds))
    throw std::invalid_argument(std::string(name) + " = " + py::repr(py::float_(seconds)).cast<std::string>() +
                                ": must be a finite time >= 0 (s)");
  return sim.steps(seconds);
}

RenderOptions frame_options(PySimulation& self, const std::optional<std::string>& color,
                            const std::optional<std::string>& view, std::optional<double> pixels_per_cm,
                            bool overlay) {
  RenderOptions o = render_options(self.session().scenario);
  o.overlay_text = settings_text(self.sim().backend().name(), self.sim().model(), self.session().init);
  if (color) {
    if (*color != "species" && *color != "speed")
      throw std::invalid_argument("color = '" + *color + "': 'species' or 'speed' (as video.color)");
    o.color = *color == "speed" ? ColorMode::Speed : ColorMode::Species;
  }
  if (view) {
    if (*view != "full" && *view != "window" && *view != "fold")
      throw std::invalid_argument("view = '" + *view + "': 'full', 'window' or 'fold' (as video.view)");
    o.view = *view == "window" ? ViewMode::Window : *view == "fold" ? ViewMode::Fold : ViewMode::Full;
  }
  if (pixels_per_cm) {
    if (!(*pixels_per_cm > 0) || !std::isfinite(*pixels_per_cm))
      throw std::invalid_argument("pixels_per_cm must be positive (px/cm)");
    o.pixels_per_cm = *pixels_per_cm;
  }
  o.overlay = overlay;
  return o;
}

py::array render(PySimulation& self, const std::optional<std::string>& color, const std::optional<std::string>& view,
                 std::optional<double> pixels_per_cm, bool overlay) {
  const auto held = self.lock("render");
  const RenderOptions o = frame_options(self, color, view, pixels_per_cm, overlay);
  cv::Mat rgb;
  {
    py::gil_scoped_release nogil;
    const Simulation& sim = self.sim();
    const cv::Mat bgr = render_frame(sim.state(), sim.model(), sim.time(), o);
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  }
  py::array_t<std::uint8_t> out({py::ssize_t(rgb.rows), py::ssize_t(rgb.cols), py::ssize_t(3)});
  for (int r = 0; r < rgb.rows; ++r)
    std::memcpy(out.mutable_data(r, 0, 0), rgb.ptr<std::uint8_t>(r), std::size_t(rgb.cols) * 3);
  return std::move(out);
}

void record_dump(PySimulation& self, const fs::path& path, std::optional<double> interval, bool append) {
  const auto held = self.lock("record_dump");
  Simulation& sim = self.sim();
  const double every = interval.value_or(self.session().scenario.dump_interval);
  if (!(every > 0) || !std::isfinite(every))
    throw std::invalid_argument("interval = " + py::repr(py::float_(every)).cast<std::string>() +
                                ": must be a positive time (s)");
  auto rec = std::make_unique<DumpRecorder>(path, sim.model(), Cadence(every, sim.model().dt), append);
  if (!append) rec->write(sim.time(), sim.step(), sim.state());
  sim.detach_all();
  if (self.dump) self.dump->close();
  self.dump = std::move(rec);
  sim.attach(*self.dump);
}

void write_dump(PySimulation& self, const fs::path& path, bool append) {
  const auto held = self.lock("write_dump");
  const Simulation& sim = self.sim();
  std::error_code ec;
  if (self.dump && fs::equivalent(path, self.dump->path(), ec)) {
    self.dump->write(sim.time(), sim.step(), sim.state());
    return;
  }
  DumpRecorder(path, sim.model(), Cadence(), append).write(sim.time(), sim.step(), sim.state());
}

void bind_model(py::module_& m) {
  py::class_<Model>(m, "Model", R"doc(
The resolved physical parameters of a simulation (cgs units), read-only:
Simulation.model. The same numbers every backend is made from.)doc")
      .def_readonly("Lx", &Model::Lx, "tray length along the drive, periodic (cm)")
      .def_readonly("Ly", &Model::Ly, "distance between the walls y = 0 and y = Ly (cm)")
      .def_property_readonly("amplitude", [](const Model& x) { return x.drive.amplitude; }, "drive amplitude A (cm)")
      .def_property_readonly("frequency", [](const Model& x) { return x.drive.frequency; }, "drive frequency nu (Hz)")
      .def_readonly("kn", &Model::kn, "contact spring constant (g/s^2)")
      .def_readonly("restitution", &Model::restitution, "normal restitution e, every pair and wall (1)")
      .def_readonly("Gamma", &Model::Gamma, "noise strength (g^2 cm^2 s^-3)")
      .def_readonly("dt", &Model::dt, "time step of the backend (s)")
      .def_readonly("seed", &Model::seed, "keys every random number (integer)")
      .def_property_readonly(
          "mass", [](const Model& x) { return py::make_tuple(x.species[0].mass, x.species[1].mass); },
          "(big, small) disc mass M (g)")
      .def_property_readonly(
          "drag", [](const Model& x) { return py::make_tuple(x.species[0].drag, x.species[1].drag); },
          "(big, small) drag coefficient mu (g/s)")
      .def_property_readonly(
          "noise_distribution",
          [](const Model& x) { return x.noise_distribution == NoiseDistribution::Uniform ? "uniform" : "gaussian"; },
          "distribution of the unit-variance noise variates: 'uniform' or 'gaussian'")
      .def(
          "tray_velocity", [](const Model& x, double t) { return x.drive.velocity(t); }, py::arg("t"),
          "v_tray(t) = A w sin(w t), w = 2 pi nu (cm/s) at time t (s)")
      .def(
          "tray_position", [](const Model& x, double t) { return x.drive.position(t); }, py::arg("t"),
          "x_tray(t) = -A cos(w t) (cm) at time t (s)")
      .def("__repr__", [](const Model& x) {
        return "<trayseg.Model: tray " + py::repr(py::float_(x.Lx)).cast<std::string>() + " x " +
               py::repr(py::float_(x.Ly)).cast<std::string>() + " cm, dt " +
               py::repr(py::float_(x.dt)).cast<std::string>() + " s, seed " + std::to_string(x.seed) + ">";
      });
}

// The constructor and Simulation.resume.
void bind_construction(py::class_<PySimulation>& c) {
  c.def(py::init([](const fs::path& scenario, const py::object& set, int threads, const py::object& state,
                    bool progress) {
          check_threads(threads);
          const std::vector<std::string> overrides = overrides_of(set);
          std::optional<DiscState> custom;
          if (!state.is_none()) custom = disc_state_from_python(state);
          std::vector<std::string> warnings;
          Session s;
          {
            py::gil_scoped_release nogil;  // packing a dense start takes seconds
            s = open_scenario(scenario.string(), overrides, threads, custom ? &*custom : nullptr, &warnings);
          }
          warn_all(warnings);
          return std::make_unique<PySimulation>(std::move(s), progress);
        }),
        py::arg("scenario"), py::kw_only(), py::arg("set") = py::none(), py::arg("threads") = 0,
        py::arg("state") = py::none(), py::arg("progress") = true, R"doc(scenario   a scenario file (TOML, the schema of `trayseg run`; str or path).
set        overrides, as `--set key=value`: a dict {"run.dt": 2.5e-5} or a
           list ["run.dt=2.5e-5"]. Values: bool, int, float (its repr),
           str (verbatim, as on the command line), or a list of them.
threads    worker threads of the reference backend (0 = all cores); the
           results do not depend on it. Box2D steps on one.
state      a custom initial state instead of the scenario's packing: a
           trayseg.State, or a dict of 1-D arrays x, y (cm), diameter (cm),
           species (0 big, 1 small) and optionally vx, vy (cm/s), fixed.
           Floats must be float64, every array one entry per disc, values
           finite, x in [0, Lx), y in [0, Ly]; the scenario's species counts
           and [init] are then ignored (as for init.kind = "file"). The
           state must pass the guard of `trayseg run` (overlaps, speeds).
progress   print the CLI's progress line on sys.stderr while advancing.

The initial state is built and checked as `trayseg run` does (packing from
run.seed, the initial-state guard, the backend's overlap check); nothing is
written. Scenario warnings are issued as trayseg.ScenarioWarning.
Raises ScenarioError (ValueError) for a refused scenario, ValueError or
TypeError for a refused state.)doc");
  c.def_static(
      "resume",
      [](const fs::path& checkpoint, int threads, bool progress) {
        check_threads(threads);
        Session s;
        {
          py::gil_scoped_release nogil;
          s = open_checkpoint(checkpoint, threads);
        }
        return std::make_unique<PySimulation>(std::move(s), progress);
      },
      py::arg("checkpoint"), py::kw_only(), py::arg("threads") = 0, py::arg("progress") = true, R"doc(Continues a run from a checkpoint file: one written by save_checkpoint(),
or a run folder's checkpoint.bin written by `trayseg run`. The reference
backend continues bit-identically (as `trayseg resume`); Box2D continues
from its restored state (see the Box2D backend's notes). Raises
CheckpointError (ValueError) with the message `trayseg resume` prints.)doc");
}

// advance, advance_to, advance_steps.
void bind_advance(py::class_<PySimulation>& c) {
  c.def(
      "advance",
      [](PySimulation& self, double seconds, std::optional<bool> progress) {
        std::uint64_t target;
        {
          const auto held = self.lock("advance");
          target = self.sim().step() + steps_checked(self.sim(), seconds, "seconds");
        }
        self.advance_until(target, progress);
      },
      py::arg("seconds"), py::arg("progress") = py::none(), R"doc(Advances by `seconds` of simulated time (s), rounded to whole steps of dt.
The GIL is released while the engine steps, in pieces of about 0.2 s of
wall time; between pieces the progress line is updated (progress=None: the
Simulation's setting) and Ctrl-C is looked at.

Raises SimulationError when the failure guard stops the run (a state not
finite, a disc outside the tray, an overlap above the limit): the message is
the one `trayseg run` prints; the simulation is put back at the last state
that passed the guard (at most one piece earlier; e.back_at_step tells
which step) and stays usable; e.state holds the refused state.
Ctrl-C raises KeyboardInterrupt after the current piece, at a state that
passed the guard.)doc");
  c.def(
      "advance_to",
      [](PySimulation& self, double time, std::optional<bool> progress) {
        std::uint64_t target;
        {
          const auto held = self.lock("advance_to");
          target = steps_checked(self.sim(), time, "time");
        }
        self.advance_until(target, progress);
      },
      py::arg("time"), py::arg("progress") = py::none(),
      "Advances to the step nearest `time` (s), as `trayseg run` counts\n"
      "run.duration (nothing if the simulation is there or beyond). See advance().");
  c.def(
      "advance_steps",
      [](PySimulation& self, std::uint64_t steps, std::optional<bool> progress) {
        std::uint64_t target;
        {
          const auto held = self.lock("advance_steps");
          target = self.sim().step() + steps;
        }
        self.advance_until(target, progress);
      },
      py::arg("steps"), py::arg("progress") = py::none(),
      "Advances by a whole number of steps of dt. See advance().");
}

// state, render, the dump and checkpoints.
void bind_outputs(py::class_<PySimulation>& c) {
  c.def(
      "state", [](PySimulation& self) {
        const auto held = self.lock("state");
        return snapshot(self.sim());
      },
      R"doc(A snapshot of the discs now (positions cm, velocities cm/s, diameters,
species, fixed flags, time s, step): the state read at the last stop, which
passed the guard. Its arrays are read-only numpy views into the snapshot's
own copy: they stay valid after this Simulation is deleted and do not change
when it advances. State.to_dict() gives writable copies.)doc");
  c.def("render", &render, py::arg("color") = py::none(), py::arg("view") = py::none(),
        py::arg("pixels_per_cm") = py::none(), py::arg("overlay") = true, R"doc(The video frame of the state now, as `trayseg run` renders it for
video.mp4 (the scenario's [video] keys, the same overlay line), as an
H x W x 3 uint8 array in RGB order (matplotlib's imshow shows it as is).
color: 'species' or 'speed'; view: 'full', 'window' or 'fold';
pixels_per_cm: scale (px/cm, lowered to fit 1920 px); None = the scenario's.)doc");
  c.def("record_dump", &record_dump, py::arg("path"), py::arg("interval") = py::none(), py::arg("append") = false,
        R"doc(Writes a LAMMPS text dump as the simulation advances, in the format of
`trayseg run`'s dump.lammpstrj: a frame of the state now (unless append),
then a frame at every multiple of `interval` of simulated time (s; None =
run.dump_interval) counted from t = 0 on the grid `trayseg run` uses. A run
driven to run.duration from a fresh Simulation gives the same bytes as the
CLI's dump when run.duration is a multiple of the interval (the CLI also
writes the last state: add it with write_dump(path)). append=True continues
a file (after resume). Replaces an earlier recording; stop_dump() ends it.)doc");
  c.def(
      "stop_dump",
      [](PySimulation& self) {
        const auto held = self.lock("stop_dump");
        self.sim().detach_all();
        if (self.dump) self.dump->close();
        self.dump.reset();
      },
      "Ends the recording started by record_dump() and closes its file.");
  c.def("write_dump", &write_dump, py::arg("path"), py::arg("append") = true,
        "Appends (or writes, append=False) one dump frame of the state now\n"
        "(the format of dump.lammpstrj).");
  c.def(
      "save_checkpoint",
      [](PySimulation& self, const fs::path& path) {
        const auto held = self.lock("save_checkpoint");
        const Checkpoint ck = checkpoint_of(self.session());
        py::gil_scoped_release nogil;
        write_checkpoint_file(path, ck);
      },
      py::arg("path"), R"doc(Writes a checkpoint of the state now to `path` (the format of the CLI's
checkpoint.bin; written to path.tmp, synced, then renamed). Continue it with
Simulation.resume(path).)doc");
}

// Properties and __repr__.
void bind_properties(py::class_<PySimulation>& c) {
  c.def_property_readonly(
      "step",
      [](PySimulation& self) {
        const auto held = self.lock("step");
        return self.sim().step();
      },
      "steps of dt done");
  c.def_property_readonly(
      "time",
      [](PySimulation& self) {
        const auto held = self.lock("time");
        return self.sim().time();
      },
      "simulated time, step * dt (s)");
  c.def_property_readonly(
      "dt", [](const PySimulation& self) { return self.sim().model().dt; },
      "time step (s): run.dt, or box2d.dt for the Box2D backend");
  c.def_property_readonly(
      "duration", [](const PySimulation& self) { return self.session().scenario.duration; },
      "run.duration of the scenario (s): where `trayseg run` stops");
  c.def_property_readonly(
      "model", [](const PySimulation& self) { return self.sim().model(); }, "the resolved parameters (trayseg.Model)");
  c.def_property_readonly(
      "backend", [](const PySimulation& self) { return self.sim().backend().name(); }, "'reference' or 'box2d'");
  c.def_property_readonly(
      "threads", [](const PySimulation& self) { return self.sim().backend().threads(); },
      "worker threads the backend steps with");
  c.def_property_readonly(
      "discs", [](const PySimulation& self) { return self.session().init.size(); }, "number of discs");
  c.def_property_readonly(
      "scenario", [](const PySimulation& self) { return self.session().scenario_toml; },
      "the resolved scenario as TOML text (what `trayseg run` writes to scenario.toml)");
  c.def_property_readonly(
      "source", [](const PySimulation& self) { return self.session().scenario.source; },
      "the scenario file the run started from");
  c.def_property_readonly(
      "wall_seconds",
      [](PySimulation& self) {
        const auto held = self.lock("wall_seconds");
        return self.sim().wall_seconds();
      },
      "wall time spent advancing by this object so far (s)");
  c.def_readwrite("progress", &PySimulation::progress, "default of advance(progress=None): the progress line");
  c.def("__repr__", [](PySimulation& self) {
    const auto held = self.lock("__repr__");
    const Simulation& sim = self.sim();
    return "<trayseg.Simulation: " + self.session().scenario.source + ", " + sim.backend().name() + ", " +
           std::to_string(sim.state().size()) + " discs, step " + std::to_string(sim.step()) + ", t = " +
           py::repr(py::float_(sim.time())).cast<std::string>() + " s>";
  });
}

}  // namespace

void bind_simulation(py::module_& m) {
  bind_model(m);
  py::class_<PySimulation> c(m, "Simulation", R"doc(
A run of a scenario, driven from Python: the same scenario schema, initial
state, backends, failure guard and bits as `trayseg run`.

    sim = trayseg.Simulation("scenarios/stripes.toml",
                             set={"run.dt": 2.5e-5, "run.seed": 3}, threads=2)
    sim.advance(10.0)           # simulated seconds
    st = sim.state()            # a trayseg.State: numpy arrays x, y, vx, vy, ...

Units: cgs (cm, g, s) everywhere. Time advances in steps of dt (s); a time
is converted to the nearest whole number of steps.

  advance(seconds), advance_to(time), advance_steps(n)   step the engine
  state()               a State: positions (cm), velocities (cm/s), ...
  render()              the video frame, H x W x 3 uint8 RGB
  step, time (s), dt (s), model (Model: the parameters), discs, backend
  record_dump(path), save_checkpoint(path), Simulation.resume(path)

Threads: advance() releases the GIL while the engine steps, so other Python
threads run meanwhile, and two Simulations in two threads step in parallel.
One Simulation is used by one thread at a time: a call while another thread
advances it raises RuntimeError.

Errors: a refused scenario raises ScenarioError (a ValueError) with the
message `trayseg run` prints after "error: "; a refused custom state raises
ValueError; a guard stop raises SimulationError (a RuntimeError); Ctrl-C
while advancing raises KeyboardInterrupt. In every case the Simulation is
either not made, or left at a state that passed the guard and stays usable.)doc");
  bind_construction(c);
  bind_advance(c);
  bind_outputs(c);
  bind_properties(c);
}

}  // namespace trayseg::python
