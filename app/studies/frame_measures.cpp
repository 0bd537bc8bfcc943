#include "app/studies/frame_measures.hpp"

#include <cmath>
#include <limits>

namespace trayseg {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

FrameMeasures measure_frame(const DiscState& d, double Lx, double Ly, const Model* model, const FrameOptions& o) {
  FrameMeasures f;
  for (std::uint8_t s : d.species) f.big += s == 0;
  f.small = d.size() - f.big;
  f.segregation = segregation_order(d, Lx, Ly, o.segregation);
  f.structure_factor = big_structure_factor(d, Lx, Ly);
  f.stripes = stripe_pattern(f.structure_factor, Lx);
  f.bond_order = big_bond_order(d, Lx, Ly, o.psi6_cutoff);
  if (f.big > 0) {
    f.g = big_pair_correlation(d, Lx, Ly, o.g_r);
    f.structure = classify_structure(f.g);
  }
  if (model) f.kinetics = species_kinetics(d, *model);
  return f;
}

double FrameMeasures::m_star() const { return big ? double(stripes.m_star) : kNaN; }
double FrameMeasures::wavelength() const { return big ? stripes.wavelength : kNaN; }
double FrameMeasures::Sx_peak() const { return big ? stripes.Sx_peak : kNaN; }
double FrameMeasures::my_star() const { return big ? double(stripes.my_star) : kNaN; }
double FrameMeasures::Sy_peak() const { return big ? stripes.Sy_peak : kNaN; }
double FrameMeasures::D_b() const { return big ? g.D_b : kNaN; }
double FrameMeasures::g_peak1_r() const { return big ? structure.first.r : kNaN; }
double FrameMeasures::g_peak1() const { return big ? structure.first.height : kNaN; }

double FrameMeasures::g_at_sqrt3() const {
  if (!big) return kNaN;
  const std::size_t k = std::size_t(std::sqrt(3.0) * g.D_b / g.bin_width);
  return k < g.g.size() ? g.g[k] : kNaN;
}

double FrameMeasures::g_sqrt3_r() const { return structure.sqrt3.height > 0 ? structure.sqrt3.r : kNaN; }
double FrameMeasures::g_sqrt3() const { return structure.sqrt3.height > 0 ? structure.sqrt3.height : kNaN; }

double FrameMeasures::g_sqrt3_prominence() const {
  return structure.sqrt3.height > 0 ? structure.sqrt3_prominence : kNaN;
}

double FrameMeasures::sqrt3_peak() const { return big ? double(structure.has_sqrt3_peak) : kNaN; }

double FrameMeasures::kT(int species) const {
  return kinetics && (*kinetics)[species].count ? (*kinetics)[species].kT : kNaN;
}

double FrameMeasures::mean_vx(int species) const {
  return kinetics && (*kinetics)[species].count ? (*kinetics)[species].mean_vx : kNaN;
}

}  // namespace trayseg
