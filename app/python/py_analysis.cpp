// trayseg.analyze: the measures of physics/analysis/analysis.hpp of one
// state, with the options and defaults of `trayseg analyze`.
#include "app/python/py_analysis.hpp"

#include "app/python/py_state.hpp"
#include "app/python/session.hpp"
#include "physics/analysis/analysis.hpp"
#include "physics/analysis/observables.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>

namespace trayseg::python {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

py::array_t<double> array_of(const std::vector<double>& v) {
  py::array_t<double> a(py::ssize_t(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

struct Options {
  double neighbour_factor, psi6_cutoff, gr_bin, gr_rmax;
  int shuffles;
  std::uint64_t seed;
};

void order_and_stripes(const DiscState& d, double Lx, double Ly, const Options& o, std::size_t nb, py::dict& out) {
  SegregationOptions so;
  so.neighbour_factor = o.neighbour_factor;
  so.shuffles = o.shuffles;
  so.seed = o.seed;
  const Segregation seg = segregation_order(d, Lx, Ly, so);
  out["order"] = seg.order;
  out["like"] = seg.like;
  out["like_shuffled"] = seg.like_shuffled;
  out["big_counted"] = seg.big_counted;
  const StructureFactor sf = big_structure_factor(d, Lx, Ly);
  const StripePattern sp = stripe_pattern(sf, Lx);
  std::vector<double> kx(sf.Sx.size());
  for (std::size_t m = 0; m < kx.size(); ++m) kx[m] = 2 * kPi * double(m + 1) / Lx;
  out["kx"] = array_of(kx);
  out["Sx"] = array_of(sf.Sx);
  out["Sy"] = array_of(sf.Sy);
  out["m_star"] = nb ? double(sp.m_star) : kNaN;
  out["wavelength"] = nb ? sp.wavelength : kNaN;
  out["Sx_peak"] = nb ? sp.Sx_peak : kNaN;
  out["my_star"] = nb ? double(sp.my_star) : kNaN;
  out["Sy_peak"] = nb ? sp.Sy_peak : kNaN;
  out["stripe_threshold"] = sp.threshold;
  out["orientation"] = to_string(sp.orientation);
}

void local_structure(const DiscState& d, double Lx, double Ly, const Options& o, std::size_t nb, py::dict& out) {
  const BondOrder bo = big_bond_order(d, Lx, Ly, o.psi6_cutoff);
  out["psi6_global"] = bo.global;
  out["psi6_local"] = bo.local;
  out["psi6_neighbours"] = bo.mean_neighbours;
  PairCorrelation g;
  StructureTest st;
  if (nb > 0) {
    PairCorrelationOptions go;
    go.bin_width = o.gr_bin;
    go.r_max = o.gr_rmax;
    g = big_pair_correlation(d, Lx, Ly, go);
    st = classify_structure(g);
  }
  out["r"] = array_of(g.r);
  out["g"] = array_of(g.g);
  out["g_error"] = array_of(g.g_error);
  out["D_b"] = nb ? g.D_b : kNaN;
  out["phase"] = to_string(st.phase);
  out["first_peak_r"] = nb ? st.first.r : kNaN;
  out["first_peak_height"] = nb ? st.first.height : kNaN;
  out["sqrt3_peak_r"] = st.sqrt3.height > 0 ? st.sqrt3.r : kNaN;
  out["sqrt3_peak_height"] = st.sqrt3.height > 0 ? st.sqrt3.height : kNaN;
  out["has_sqrt3_peak"] = st.has_sqrt3_peak;
}

py::dict analyze(const py::object& state, const py::object& model, const Options& o) {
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
  if (!(o.shuffles >= 1)) throw std::invalid_argument("shuffles must be >= 1 (permutations)");
  if (!(o.gr_bin > 0) || !(o.gr_rmax > o.gr_bin)) throw std::invalid_argument("need 0 < gr_bin < gr_rmax (units of D_b)");
  std::size_t nb = 0;
  for (std::uint8_t s : d.species) nb += s == 0;
  py::dict out;
  if (snapshot) {
    out["time"] = state.cast<const PyState&>().time;
    out["step"] = state.cast<const PyState&>().step;
  }
  out["discs"] = d.size();
  out["big"] = nb;
  order_and_stripes(d, Lx, Ly, o, nb, out);
  local_structure(d, Lx, Ly, o, nb, out);
  if (!model.is_none()) {
    const auto k = species_kinetics(d, model.cast<const Model&>());
    out["kT_big"] = k[0].count ? k[0].kT : kNaN;
    out["kT_small"] = k[1].count ? k[1].kT : kNaN;
    out["mean_vx_big"] = k[0].count ? k[0].mean_vx : kNaN;
    out["mean_vx_small"] = k[1].count ? k[1].mean_vx : kNaN;
  }
  return out;
}

}  // namespace

void bind_analysis(py::module_& m) {
  m.def(
      "analyze",
      [](const py::object& state, const py::object& model, double neighbour_factor, int shuffles,
         std::uint64_t seed, double gr_bin, double gr_rmax, double psi6_cutoff) {
        return analyze(state, model, Options{neighbour_factor, psi6_cutoff, gr_bin, gr_rmax, shuffles, seed});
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
