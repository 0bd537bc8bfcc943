// trayseg.analyze: the measures of one state that `trayseg analyze` writes
// per frame (measure_frame, app/studies/frame_measures.hpp), with its
// options and defaults.
#include "app/python/py_analysis.hpp"

#include "app/python/py_state.hpp"
#include "app/python/session.hpp"
#include "app/studies/frame_measures.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

namespace trayseg::python {

namespace {

py::array_t<double> array_of(const std::vector<double>& v) {
  py::array_t<double> a(py::ssize_t(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// order .. orientation, with the structure factor's arrays.
void order_and_stripes(const FrameMeasures& f, double Lx, py::dict& out) {
  out["order"] = f.segregation.order;
  out["like"] = f.segregation.like;
  out["like_shuffled"] = f.segregation.like_shuffled;
  out["big_counted"] = f.segregation.big_counted;
  std::vector<double> kx(f.structure_factor.Sx.size());
  for (std::size_t m = 0; m < kx.size(); ++m) kx[m] = 2 * kPi * double(m + 1) / Lx;
  out["kx"] = array_of(kx);
  out["Sx"] = array_of(f.structure_factor.Sx);
  out["Sy"] = array_of(f.structure_factor.Sy);
  out["m_star"] = f.m_star();
  out["wavelength"] = f.wavelength();
  out["Sx_peak"] = f.Sx_peak();
  out["my_star"] = f.my_star();
  out["Sy_peak"] = f.Sy_peak();
  out["stripe_threshold"] = f.stripes.threshold;
  out["orientation"] = to_string(f.stripes.orientation);
}

// psi6 .. has_sqrt3_peak, with g(r)'s arrays.
void local_structure(const FrameMeasures& f, py::dict& out) {
  out["psi6_global"] = f.bond_order.global;
  out["psi6_local"] = f.bond_order.local;
  out["psi6_neighbours"] = f.bond_order.mean_neighbours;
  out["r"] = array_of(f.g.r);
  out["g"] = array_of(f.g.g);
  out["g_error"] = array_of(f.g.g_error);
  out["D_b"] = f.D_b();
  out["phase"] = to_string(f.structure.phase);
  out["first_peak_r"] = f.g_peak1_r();
  out["first_peak_height"] = f.g_peak1();
  out["sqrt3_peak_r"] = f.g_sqrt3_r();
  out["sqrt3_peak_height"] = f.g_sqrt3();
  out["has_sqrt3_peak"] = f.structure.has_sqrt3_peak;
}

py::dict analyze(const py::object& state, const py::object& model, const FrameOptions& o) {
  const bool snapshot = py::isinstance<PyState>(state);
  if (!snapshot && model.is_none())
    throw py::type_error("analyze: a dict of arrays needs the model (the tray Lx, Ly): analyze(state, sim.model)");
  if (!model.is_none() && !py::isinstance<Model>(model))
    throw py::type_error("analyze: model must be a trayseg.Model (Simulation.model)");
  const DiscState d = disc_state_from_python(state);
  double Lx, Ly;
  if (snapshot) {
    const PyState& s = state.cast<const PyState&>();
    Lx = s.Lx;
    Ly = s.Ly;
  } else {
    const Model& m = model.cast<const Model&>();
    check_custom_state(d, m);
    Lx = m.Lx;
    Ly = m.Ly;
  }
  if (!(o.segregation.shuffles >= 1)) throw std::invalid_argument("shuffles must be >= 1 (permutations)");
  if (!(o.g_r.bin_width > 0) || !(o.g_r.r_max > o.g_r.bin_width))
    throw std::invalid_argument("need 0 < gr_bin < gr_rmax (units of D_b)");
  const Model* kinetics = model.is_none() ? nullptr : &model.cast<const Model&>();
  const FrameMeasures f = measure_frame(d, Lx, Ly, kinetics, o);
  py::dict out;
  if (snapshot) {
    out["time"] = state.cast<const PyState&>().time;
    out["step"] = state.cast<const PyState&>().step;
  }
  out["discs"] = d.size();
  out["big"] = f.big;
  order_and_stripes(f, Lx, out);
  local_structure(f, out);
  if (f.kinetics) {
    out["kT_big"] = f.kT(0);
    out["kT_small"] = f.kT(1);
    out["mean_vx_big"] = f.mean_vx(0);
    out["mean_vx_small"] = f.mean_vx(1);
  }
  return out;
}

}  // namespace

void bind_analysis(py::module_& m) {
  m.def(
      "analyze",
      [](const py::object& state, const py::object& model, double neighbour_factor, int shuffles,
         std::uint64_t seed, double gr_bin, double gr_rmax, double psi6_cutoff) {
        FrameOptions o;
        o.segregation.neighbour_factor = neighbour_factor;
        o.segregation.shuffles = shuffles;
        o.segregation.seed = seed;
        o.psi6_cutoff = psi6_cutoff;
        o.g_r.bin_width = gr_bin;
        o.g_r.r_max = gr_rmax;
        return analyze(state, model, o);
      },
      py::arg("state"), py::arg("model") = py::none(), py::kw_only(), py::arg("neighbour_factor") = 1.2,
      py::arg("shuffles") = 4, py::arg("seed") = 1, py::arg("gr_bin") = 0.05, py::arg("gr_rmax") = 4.0,
      py::arg("psi6_cutoff") = 1.4, R"doc(The measures `trayseg analyze` writes per frame (physics.md, "Analysis
definitions"), of one state: a trayseg.State (model optional: it adds the
kinetic measures), or a dict of arrays as Simulation(state=...) takes
(model required, for the tray). Keys of the result:

  order, like, like_shuffled   segregation order parameter: mixed 0,
                               segregated 1 (1); neighbours within
                               neighbour_factor x contact distance
  kx, Sx                       S(k_x) of the big discs at k_x = 2 pi m / Lx
                               (1/cm), m = 1, 2, ... (arrays)
  Sy                           wall-mode profile S_y(m) (array)
  m_star, wavelength           stripe pairs along x (S_x peak), Lx / m_star (cm)
  Sx_peak, Sy_peak, my_star, stripe_threshold, orientation
                               'none', 'perpendicular' or 'parallel'
  psi6_global, psi6_local, psi6_neighbours   bond order of the big discs
  r, g, g_error                g(r) of the big discs: bin centres (cm),
                               g (1), Poisson error (arrays); bins of
                               gr_bin D_b up to gr_rmax D_b
  D_b, phase                   mean big diameter (cm); 'none', 'liquid',
                               'crystal' (the sqrt(3) D peak test)
  first_peak_r, first_peak_height, sqrt3_peak_r, sqrt3_peak_height,
  has_sqrt3_peak               g(r) peaks, r in units of D_b
  kT_big, kT_small             M <|v - <v>|^2> / 2 per species (erg; model given)
  mean_vx_big, mean_vx_small   species mean x velocity (cm/s; model given)
  time, step, discs, big       (time and step for a State)

Without big discs, the big-disc measures are NaN.)doc");
}

}  // namespace trayseg::python
