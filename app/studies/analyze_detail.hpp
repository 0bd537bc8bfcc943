// Internal to `trayseg analyze` (analyze.cpp reads and measures,
// analyze_output.cpp writes): what the steps hand on.
#pragma once

#include "app/io/dump.hpp"
#include "app/studies/analyze.hpp"
#include "physics/analysis/analysis.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace trayseg::analyze_detail {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One cell of analysis.csv: a number (empty when not finite) or a text.
struct Cell {
  double v = kNaN;
  std::string text;  // non-empty: a text column
};

using Row = std::vector<Cell>;

std::string csv_cell(const Cell& c);

// Where the inputs are.
struct Inputs {
  fs::path dump;
  std::optional<fs::path> scenario;
  fs::path folder;  // default output folder
};

struct OutputPaths {
  fs::path csv, json, g_r, spectrum;
};

// The input read and checked: the dump's frames, with what the scenario
// (or the options standing in for one) adds.
struct Loaded {
  Inputs where;
  std::vector<DumpFrame> frames;
  std::vector<double> times;    // per frame (s); NaN when unknown
  double Lx = 0, Ly = 0;        // the dump's box (cm)
  std::size_t discs = 0;        // per frame
  double frequency = 0;         // drive frequency (Hz); 0 = no drive
  std::optional<Model> model;   // masses for kT, from the scenario
  std::size_t average_first = 0;  // first frame of the g(r) average
};

// What the frames gave.
struct Measured {
  std::vector<Row> rows;  // one per frame, the columns of kAnalysisColumns
  std::size_t msd_frames = 0;
  PairCorrelation g_mean, g_final;
  std::vector<double> spectrum_t;                 // frames of known time (s)
  std::vector<std::vector<double>> spectra;       // their |h_m| (cm)
  ClusterStats clusters_final;
  Interface interface_final;
  StripeProfile profile_final;  // the final frame's real-space stripe profile
};

// Writes analysis.csv, g_r.csv and interface_spectrum.csv (creating the
// folder); throws std::runtime_error naming the file that fails.
void write_tables(const OutputPaths& out, const Measured& m);

// analysis.json's content.
nlohmann::json analysis_json(const AnalyzeOptions& o, const Loaded& in, const Measured& m);

// Writes `j` to `file`; throws std::runtime_error naming it when that fails.
void write_json(const fs::path& file, const nlohmann::json& j);

}  // namespace trayseg::analyze_detail
