// Disc states between numpy and C++: trayseg.State (a snapshot whose arrays
// are read-only views into its own memory, so they keep the snapshot alive
// and never see the simulation change) and the validated conversion of a
// State or a mapping of arrays into a DiscState.
#pragma once

#include "physics/backend.hpp"

#include <pybind11/pybind11.h>

#include <cstdint>

namespace trayseg::python {

namespace py = pybind11;

// trayseg.State: discs at one step of one simulation.
struct PyState {
  DiscState d;
  double time = 0;         // (s)
  std::uint64_t step = 0;
  double Lx = 0, Ly = 0;   // tray (cm)
};

// A State, or a mapping with 1-D arrays x, y, diameter, species and
// optionally vx, vy, fixed (zeros when left out). Float arrays must have
// dtype float64 (no silent conversion), species and fixed an integer or
// bool dtype, every array one entry per disc. Throws ValueError
// (std::invalid_argument) or TypeError naming the key; the values
// themselves are checked by check_custom_state (session.hpp).
DiscState disc_state_from_python(const py::handle& obj);

void bind_state(py::module_& m);

}  // namespace trayseg::python
