// What the sources of `trayseg accuracy` share (accuracy*.cpp): constants,
// number helpers and the report writers. Not an interface for other code.
#pragma once

#include "app/studies/accuracy.hpp"
#include "app/util/format.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace trayseg::accuracy::detail {

inline const TrayDrive kPaperDrive{1.2, 12.0};  // A (cm), nu (Hz): physics.md

// The paper's model for isolated tests: no drive, no noise and no drag
// (drag 1e-300 g/s: tau -> infinity), so collisions are the contact law alone.
Model isolated_model(double dt);

inline std::string fmt(double v, const char* f = "%.6g") { return format_number(v, f); }

inline double wrap_angle(double a) { return std::remainder(a, 2 * kPi); }

// Relative difference |a - b| / |b|; NaN if either is NaN or b = 0.
inline double rel(double a, double b) {
  if (!std::isfinite(a) || !std::isfinite(b) || b == 0) return kNaN;
  return std::fabs(a - b) / std::fabs(b);
}

// max that keeps NaN: an observable with one unmeasurable case is unmeasured.
inline void fold_max(double& acc, double v) {
  if (std::isnan(v) || std::isnan(acc)) acc = kNaN;
  else acc = std::max(acc, v);
}

// A CSV field: 8 significant digits, empty for NaN and infinities.
inline std::string csv_num(double v) { return std::isfinite(v) ? fmt(v, "%.8g") : std::string(""); }

// ---- the report (accuracy_report.cpp) -----------------------------------------

// measurements.csv: every measured quantity of every setting.
void write_measurements(const std::filesystem::path& file, const std::vector<Measurement>& ms);
// speed_vs_error.csv: one line per setting and observable.
void write_csv(const std::filesystem::path& file, const std::vector<AccuracyRow>& rows);
// speed_vs_error_pareto.dat: each backend's Pareto front per observable, for the plot.
void write_pareto_dat(const std::filesystem::path& file, const std::vector<AccuracyRow>& rows);
// speed_vs_error.gp
std::string plot_script(const std::vector<AccuracyRow>& rows);
// segregation.csv: one row per segregation setting and seed.
void write_segregation_runs(const std::filesystem::path& file, const std::vector<Setting>& settings,
                            const std::vector<std::size_t>& seg_rows,
                            const std::vector<std::vector<SegregationRun>>& runs, int first_seed);
// The sections of speed_vs_error.md, and the whole of it.
std::string convergence_section(const std::vector<Measurement>& ref_ladder, const std::vector<AccuracyRow>& ref_rows);
std::string peer_section(const std::vector<AccuracyRow>& rows, const std::string& lammps_note,
                         const std::array<double, kObservableCount>& tol);
// phase_scan.csv: one row per scanned setting and collision case.
void write_phase_scans(const std::filesystem::path& file, const std::vector<Measurement>& ms);
// The restitution and contact time over the contact-start phases, per reference setting.
std::string phase_section(const std::vector<Measurement>& ms, const std::vector<AccuracyRow>& rows, int phases);
std::string segregation_section(const std::vector<Measurement>& ms, const std::vector<AccuracyRow>& rows,
                                const std::vector<std::size_t>& seg_rows, const AccuracyOptions& o);
std::string markdown(const std::vector<AccuracyRow>& rows, const std::array<double, kObservableCount>& tol,
                     const AccuracyOptions& o, const std::string& convergence, const std::string& phases,
                     const std::string& segregation, double wall_total, const std::string& lammps_note);

}  // namespace trayseg::accuracy::detail
