#include "app/python/py_state.hpp"

#include <pybind11/numpy.h>

#include <cstring>
#include <set>
#include <stdexcept>
#include <string>

namespace trayseg::python {

namespace {

const std::set<std::string> kKeys = {"x", "y", "vx", "vy", "diameter", "species", "fixed"};

std::string describe_dtype(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

// The value under `key` as a 1-D numpy array (numpy.asarray: lists are fine).
py::array one_d(const py::object& value, const std::string& key) {
  py::array a = py::module_::import("numpy").attr("asarray")(value);
  if (a.ndim() != 1) {
    std::string shape = "(";
    for (py::ssize_t k = 0; k < a.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(a.shape(k));
    shape += a.ndim() == 1 ? ",)" : ")";
    throw std::invalid_argument("state['" + key + "']: shape " + shape +
                                "; expected a 1-D array with one entry per disc");
  }
  return a;
}

std::vector<double> float64(const py::object& value, const std::string& key, const char* unit) {
  const py::array a = one_d(value, key);
  if (a.dtype().kind() != 'f' || a.dtype().itemsize() != 8)
    throw std::invalid_argument("state['" + key + "']: dtype " + describe_dtype(a) + "; expected float64 (" + unit +
                                "): convert with numpy.asarray(..., dtype=float)");
  const auto c = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);  // byte order
  return std::vector<double>(c.data(), c.data() + c.size());
}

// Integer or bool dtype, values 0 or 1 (checked here, before they are narrowed to bytes).
std::vector<std::uint8_t> flags(const py::object& value, const std::string& key, const char* allowed) {
  const py::array a = one_d(value, key);
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u' && kind != 'b')
    throw std::invalid_argument("state['" + key + "']: dtype " + describe_dtype(a) + "; expected an integer or bool " +
                                "dtype (" + allowed + ")");
  const auto c = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  std::vector<std::uint8_t> out(std::size_t(c.size()));
  for (py::ssize_t i = 0; i < c.size(); ++i) {
    const std::int64_t v = c.data()[i];
    if (v != 0 && v != 1)
      throw std::invalid_argument("state['" + key + "'][" + std::to_string(i) + "] = " + std::to_string(v) +
                                  ": must be " + allowed);
    out[std::size_t(i)] = std::uint8_t(v);
  }
  return out;
}

// A read-only view of `data` whose base is `owner` (it keeps the owner alive).
template <typename T>
py::array view(const std::vector<T>& data, py::handle owner, const py::dtype& dt) {
  py::array a(dt, {py::ssize_t(data.size())}, {py::ssize_t(sizeof(T))}, data.data(), owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

template <typename T>
py::array copy(const std::vector<T>& data, const py::dtype& dt) {
  py::array a(dt, {py::ssize_t(data.size())}, {py::ssize_t(sizeof(T))});
  if (!data.empty()) std::memcpy(a.mutable_data(), data.data(), data.size() * sizeof(T));
  return a;
}

}  // namespace

DiscState disc_state_from_python(const py::handle& obj) {
  if (py::isinstance<PyState>(obj)) return obj.cast<const PyState&>().d;
  if (!py::hasattr(obj, "keys") || !py::hasattr(obj, "__getitem__") || !py::hasattr(obj, "__contains__"))
    throw py::type_error("state: expected a trayseg.State or a dict of arrays (x, y, diameter, species; "
                         "optional vx, vy, fixed), not " +
                         py::str(py::type::of(obj).attr("__name__")).cast<std::string>());
  const py::object map = py::reinterpret_borrow<py::object>(obj);
  for (const py::handle key : map.attr("keys")()) {
    if (!py::isinstance<py::str>(key))
      throw py::type_error("state: keys must be str, not " +
                           py::str(py::type::of(key).attr("__name__")).cast<std::string>());
    const std::string k = key.cast<std::string>();
    if (!kKeys.count(k))
      throw std::invalid_argument("state: unknown key '" + k + "'; known: x, y, vx, vy (float64, cm and cm/s), "
                                  "diameter (float64, cm), species (0 big, 1 small), fixed (0/1 or bool)");
  }
  for (const char* k : {"x", "y", "diameter", "species"})
    if (!map.contains(k))
      throw std::invalid_argument(std::string("state: missing '") + k +
                                  "'; x, y, diameter and species are required (vx, vy, fixed default to 0)");
  auto get = [&](const char* k) { return map.attr("__getitem__")(k); };
  DiscState d;
  d.x = float64(get("x"), "x", "cm");
  d.y = float64(get("y"), "y", "cm");
  d.diameter = float64(get("diameter"), "diameter", "cm");
  d.vx = map.contains("vx") ? float64(get("vx"), "vx", "cm/s") : std::vector<double>(d.x.size(), 0.0);
  d.vy = map.contains("vy") ? float64(get("vy"), "vy", "cm/s") : std::vector<double>(d.x.size(), 0.0);
  d.species = flags(get("species"), "species", "0 (big) or 1 (small)");
  d.fixed = map.contains("fixed") ? flags(get("fixed"), "fixed", "0 or 1, or a bool")
                                  : std::vector<std::uint8_t>(d.x.size(), 0);
  return d;
}

void bind_state(py::module_& m) {
  py::class_<PyState> c(m, "State", R"doc(
The discs of a simulation at one step: a snapshot, taken by
Simulation.state(). Advancing the simulation later does not change it.

Arrays (numpy, one entry per disc, in the simulation's disc order, the
order of the dump's ids - 1):
  x, y          position (cm, float64): x in [0, Lx) (periodic), y in [0, Ly]
  vx, vy        velocity in the lab frame (cm/s, float64)
  diameter      D (cm, float64)
  species       0 = big, 1 = small (uint8)
  fixed         held in place (bool)
They are read-only views into the snapshot's own memory: each keeps the
snapshot alive (its .base), so they stay valid after the Simulation and the
State object are deleted. to_dict() gives writable copies.

Also: time (s), step (steps of dt), Lx, Ly (cm), len(state) = number of discs.
A State (or its to_dict(), edited) can start a new Simulation(state=...).)doc");
  auto arr = [&](const char* name, auto member, const char* dtype, const char* doc) {
    c.def_property_readonly(
        name,
        [member, dtype](py::object self) {
          const PyState& s = self.cast<const PyState&>();
          return view(s.d.*member, self, py::dtype(dtype));
        },
        doc);
  };
  arr("x", &DiscState::x, "float64", "x position (cm), in [0, Lx); read-only view");
  arr("y", &DiscState::y, "float64", "y position (cm), in [0, Ly]; read-only view");
  arr("vx", &DiscState::vx, "float64", "x velocity, lab frame (cm/s); read-only view");
  arr("vy", &DiscState::vy, "float64", "y velocity (cm/s); read-only view");
  arr("diameter", &DiscState::diameter, "float64", "diameter D (cm); read-only view");
  arr("species", &DiscState::species, "uint8", "0 = big, 1 = small; read-only view");
  arr("fixed", &DiscState::fixed, "bool", "held in place (not integrated); read-only view");
  c.def_readonly("time", &PyState::time, "simulated time (s)");
  c.def_readonly("step", &PyState::step, "steps of dt since the start of the run");
  c.def_readonly("Lx", &PyState::Lx, "tray length along the drive, periodic (cm)");
  c.def_readonly("Ly", &PyState::Ly, "distance between the walls (cm)");
  c.def("__len__", [](const PyState& s) { return s.d.size(); });
  c.def(
      "to_dict",
      [](const PyState& s) {
        py::dict out;
        out["x"] = copy(s.d.x, py::dtype("float64"));
        out["y"] = copy(s.d.y, py::dtype("float64"));
        out["vx"] = copy(s.d.vx, py::dtype("float64"));
        out["vy"] = copy(s.d.vy, py::dtype("float64"));
        out["diameter"] = copy(s.d.diameter, py::dtype("float64"));
        out["species"] = copy(s.d.species, py::dtype("uint8"));
        out["fixed"] = copy(s.d.fixed, py::dtype("bool"));
        return out;
      },
      "The arrays as writable copies: {x, y, vx, vy, diameter, species, fixed}; "
      "accepted by Simulation(state=...).");
  c.def("__repr__", [](const PyState& s) {
    std::size_t big = 0;
    for (std::uint8_t sp : s.d.species) big += sp == 0;
    return "<trayseg.State: " + std::to_string(s.d.size()) + " discs (" + std::to_string(big) + " big), step " +
           std::to_string(s.step) + ", t = " + py::repr(py::float_(s.time)).cast<std::string>() + " s>";
  });
}

}  // namespace trayseg::python
