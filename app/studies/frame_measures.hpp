// The measures of one state that `trayseg analyze` writes in every row of
// analysis.csv (app/studies/analyze.cpp) and trayseg.analyze returns
// (app/python/py_analysis.cpp), computed in this one place: the segregation
// order, the big discs' structure factor and stripe pattern, their bond
// order psi_6, their g(r) with its liquid/crystal test, and the species'
// kinetics (physics/analysis/analysis.hpp, observables.hpp; physics.md,
// "Analysis definitions"). What only analyze measures (the stroboscopic MSD
// across frames, clusters, the interface, the real-space stripe profile)
// stays in analyze.cpp.
#pragma once

#include "physics/analysis/analysis.hpp"
#include "physics/analysis/observables.hpp"

#include <array>
#include <cstddef>
#include <optional>

namespace trayseg {

struct FrameOptions {
  SegregationOptions segregation;  // neighbour cut-off and shuffled baseline (analyze: the defaults)
  double psi6_cutoff = 1.4;        // psi_6 neighbour cut-off (units of (D_i + D_j)/2)
  PairCorrelationOptions g_r;      // g(r) bin width and range (units of D_b)
};

// The measures of a state, and their values as analysis.csv and
// trayseg.analyze give them: NaN where a value is undefined (the stripe and
// g(r) values without big discs, the sqrt(3) candidate's values without one,
// the kinetics without a model or without discs of the species).
struct FrameMeasures {
  std::size_t big = 0;    // discs of species 0
  std::size_t small = 0;  // the others (species 1)
  Segregation segregation;
  StructureFactor structure_factor;
  StripePattern stripes;
  BondOrder bond_order;
  PairCorrelation g;        // empty without big discs
  StructureTest structure;  // the default (phase None) without big discs
  std::optional<std::array<SpeciesKinetics, kSpeciesCount>> kinetics;  // with a model only

  double m_star() const;              // stripe pairs along x
  double wavelength() const;          // Lx / m_star (cm)
  double Sx_peak() const;             // (1)
  double my_star() const;             // wall mode of the S_y peak
  double Sy_peak() const;             // (1)
  double D_b() const;                 // mean big diameter (cm)
  double g_peak1_r() const;           // first g(r) peak (units of D_b)
  double g_peak1() const;             // its smoothed height (1)
  double g_at_sqrt3() const;          // raw g in the bin holding sqrt(3) D_b (1)
  double g_sqrt3_r() const;           // the sqrt(3) candidate peak (units of D_b)
  double g_sqrt3() const;             // its smoothed height (1)
  double g_sqrt3_prominence() const;  // (1)
  double sqrt3_peak() const;          // 1 with a sqrt(3) peak, else 0
  double kT(int species) const;       // M <|v - <v>|^2> / 2 (erg)
  double mean_vx(int species) const;  // species mean x velocity (cm/s)
};

// The measures of `d` on the Lx x Ly tray (cm); `model` (masses) gives the
// kinetics, nullptr none. Throws std::invalid_argument when an option is out
// of range or g(r) cannot be measured (Ly not larger than D_b, no bin below
// Lx/2).
FrameMeasures measure_frame(const DiscState& d, double Lx, double Ly, const Model* model,
                            const FrameOptions& o = {});

}  // namespace trayseg
