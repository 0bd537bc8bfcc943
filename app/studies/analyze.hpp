// `trayseg analyze DIR`: the analysis measures (physics/analysis/analysis.hpp) of
// every frame of a run folder's dump, or of a LAMMPS dump file given directly.
//
// Input: DIR/dump.lammpstrj with DIR/scenario.toml when present (drive
// frequency and amplitude for the stroboscopic MSD, masses for kT, the time
// step for frames without ITEM: TIME), or a dump file (its box gives Lx, Ly;
// type 1 = big, 2 = small; --scenario, --frequency and --dt stand in for a
// scenario). D_b is the mean diameter of the big discs of each frame.
//
// Outputs (overwritten; in DIR, or the dump's folder, or --out):
//   analysis.csv   one row per frame, the columns of kAnalysisColumns
//   analysis.json  the final frame's row, g(r) of the final frame and averaged
//                  over the last half of the frames (or from --average-from)
//                  with its liquid/crystal classification, the interface's
//                  fastest-growing mode, the final frame's largest clusters,
//                  the conventions used
//   g_r.csv        r_over_D, r_cm, g_mean, g_mean_error, g_final, g_final_error
// --out FILE.csv names analysis.csv; the others go beside it as FILE.json and
// FILE_g_r.csv. Any other --out is a folder (created if missing).
//
// Stroboscopic MSD: frames whose time since the first frame is within 0.02
// periods of a whole number of drive periods (is_stroboscopic,
// physics/analysis/analysis.hpp, as sweep; the dump interval need not be one
// period); with no drive (amplitude or frequency 0, or none known) every
// frame. MSD is measured from the first frame. Frames without a known time
// leave the MSD empty when there is a drive.
//
// Bad input (missing folder, file or dump; unreadable or malformed dump;
// frames of different box or disc count; a bad scenario): AnalyzeError, exit 2.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "physics/analysis/analysis.hpp"

namespace trayseg {

struct AnalyzeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct AnalyzeOptions {
  std::string input;            // run folder or dump file
  std::string out;              // folder or FILE.csv ("" = the input's folder)
  std::string scenario;         // scenario file ("" = DIR/scenario.toml when DIR is a folder and has one)
  double frequency = 0;         // drive frequency without a scenario (Hz); 0 = no drive
  double dt = 0;                // time per step without a scenario, for frames without ITEM: TIME (s); 0 = unknown
  double gr_bin = 0.05;         // g(r) bin width (units of D_b)
  double gr_rmax = 4.0;         // g(r) range (units of D_b)
  double psi6_cutoff = 1.4;     // psi_6 neighbour cut-off (units of (D_i + D_j)/2)
  double interface_bin = 1.0;   // interface bin width along x (cm)
  std::size_t cluster_min = 10; // smallest cluster with a shape (discs)
  double growth_from = -std::numeric_limits<double>::infinity();  // growth-rate window start (s)
  double growth_to = std::numeric_limits<double>::infinity();     // growth-rate window end (s)
  double average_from = std::numeric_limits<double>::quiet_NaN(); // g(r) average from this time (s); NaN = last half of the frames
  double stationary_window = StationarityOptions{}.window;       // shortest stationary stretch at the end (s)
};

// The columns of analysis.csv, in order (units in analyze.cpp and analysis.json).
extern const std::vector<std::string> kAnalysisColumns;

struct AnalyzeResult {
  std::string csv, json, g_r, spectrum;  // paths written (spectrum: interface_spectrum.csv)
  std::size_t frames = 0;
  std::size_t msd_frames = 0;  // frames that entered the stroboscopic MSD
};

// Throws AnalyzeError for bad input, std::runtime_error for a failure to write.
AnalyzeResult analyze(const AnalyzeOptions& o);

// Runs analyze(): 0, 2 on bad input, 1 on a failure; messages on stderr.
int analyze_command(const AnalyzeOptions& o);

}  // namespace trayseg
