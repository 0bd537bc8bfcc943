#include "app/studies/analyze.hpp"

#include "physics/analysis/analysis.hpp"
#include "app/io/dump.hpp"
#include "physics/analysis/observables.hpp"
#include "app/driver/backend_factory.hpp"
#include "app/driver/run.hpp"
#include "app/driver/run_observers.hpp"
#include "app/io/output_folder.hpp"
#include "app/io/summary.hpp"
#include "app/setup/initial_state.hpp"
#include "app/io/scenario.hpp"
#include "app/util/format.hpp"

#include <nlohmann/json.hpp>
#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

namespace trayseg {

namespace fs = std::filesystem;

// Units: t (s); step (1); n_big, n_small (discs); order, like, like_shuffled
// (1); m_star (stripe pairs); wavelength (cm); Sx_peak, Sy_peak (1); my_star
// (wall mode); orientation ("none" | "perpendicular" | "parallel");
// psi6_global, psi6_local (1); psi6_neighbours (mean count); g_peak1_r,
// g_sqrt3_r (units of D_b); g_peak1, g_at_sqrt3 (raw g in the bin holding
// sqrt(3) D_b), g_sqrt3 (the sqrt(3) candidate peak, empty without one),
// g_sqrt3_prominence (1);
// sqrt3_peak (0/1); structure ("none" | "liquid" | "crystal"); stroboscopic
// (1 if the frame entered the MSD); msd, msd_big, msd_small (cm^2); kT_big,
// kT_small (erg); clusters (big-disc clusters >= cluster_min discs with a
// shape); cluster_elongation (1); cluster_cos2theta (1); cluster_anisotropy_x
// (1); clusters_wrapping (count); interface_mean, interface_width (cm);
// interface_m (mode); interface_amplitude (cm); interface_invalid_bins (bins).
const std::vector<std::string> kAnalysisColumns = {
    "t", "step", "n_big", "n_small", "order", "like", "like_shuffled", "m_star", "wavelength",
    "Sx_peak", "my_star", "Sy_peak", "orientation", "psi6_global", "psi6_local", "psi6_neighbours",
    "g_peak1_r", "g_peak1", "g_at_sqrt3", "g_sqrt3_r", "g_sqrt3", "g_sqrt3_prominence", "sqrt3_peak",
    "structure",
    "stroboscopic", "msd", "msd_big", "msd_small", "kT_big", "kT_small", "clusters",
    "cluster_elongation", "cluster_cos2theta", "cluster_anisotropy_x", "clusters_wrapping",
    "interface_mean", "interface_width", "interface_m", "interface_amplitude",
    "interface_invalid_bins"};

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Cell {
  double v = kNaN;
  std::string text;  // non-empty: a text column
};

using Row = std::vector<Cell>;

std::string csv_cell(const Cell& c) {
  if (!c.text.empty()) return c.text;
  if (!std::isfinite(c.v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", c.v);
  return buf;
}

nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json json_peak(const GrPeak& p) {
  return {{"r_over_D", json_number(p.r)}, {"height", json_number(p.height)}, {"error", json_number(p.error)}};
}

nlohmann::json json_structure(const StructureTest& t) {
  nlohmann::json peaks = nlohmann::json::array();
  for (const auto& p : t.peaks) peaks.push_back(json_peak(p));
  return {{"phase", to_string(t.phase)},
          {"has_sqrt3_peak", t.has_sqrt3_peak},
          {"first_peak", json_peak(t.first)},
          {"sqrt3_peak", json_peak(t.sqrt3)},
          {"second_peak", json_peak(t.second)},
          {"dip", json_number(t.dip)},
          {"sqrt3_prominence", json_number(t.sqrt3_prominence)},
          {"peaks", peaks}};
}

// Where the inputs are.
struct Inputs {
  fs::path dump;
  std::optional<fs::path> scenario;
  fs::path folder;  // default output folder
};

Inputs locate(const AnalyzeOptions& o) {
  Inputs in;
  if (o.input.empty()) throw AnalyzeError("analyze: no run folder or dump file given");
  const fs::path p(o.input);
  std::error_code ec;
  if (!fs::exists(p, ec))
    throw AnalyzeError(o.input + ": no such run folder or dump file");
  if (fs::is_directory(p, ec)) {
    in.dump = p / "dump.lammpstrj";
    in.folder = p;
    if (!fs::is_regular_file(in.dump, ec))
      throw AnalyzeError(o.input + ": the folder has no dump.lammpstrj (a run folder of `trayseg run`, "
                         "or give a dump file)");
    if (o.scenario.empty() && fs::is_regular_file(p / "scenario.toml", ec)) in.scenario = p / "scenario.toml";
  } else if (fs::is_regular_file(p, ec)) {
    in.dump = p;
    in.folder = p.has_parent_path() ? p.parent_path() : fs::path(".");
  } else {
    throw AnalyzeError(o.input + ": not a folder or a regular file");
  }
  if (!o.scenario.empty()) {
    if (!fs::is_regular_file(o.scenario, ec)) throw AnalyzeError("--scenario " + o.scenario + ": no such file");
    in.scenario = fs::path(o.scenario);
  }
  {
    std::ifstream test(in.dump);
    if (!test) throw AnalyzeError(in.dump.string() + ": cannot be read");
  }
  return in;
}

// A file given as the input that is not a dump but a scenario: a .toml
// file, or one that reads as a TOML table with keys.
bool is_scenario_file(const fs::path& p) {
  if (p.extension() == ".toml") return true;
  try {
    return !toml::parse_file(p.string()).empty();
  } catch (const std::exception&) {
    return false;
  }
}

void check_options(const AnalyzeOptions& o) {
  auto positive = [](const char* name, double v) {
    if (!(v > 0) || !std::isfinite(v))
      throw AnalyzeError(std::string(name) + " = " + std::to_string(v) + ": must be a finite number > 0");
  };
  positive("--gr-bin", o.gr_bin);
  positive("--gr-rmax", o.gr_rmax);
  if (!(o.gr_rmax > o.gr_bin)) throw AnalyzeError("--gr-rmax must be larger than --gr-bin");
  positive("--psi6-cutoff", o.psi6_cutoff);
  positive("--interface-bin", o.interface_bin);
  if (o.frequency < 0 || !std::isfinite(o.frequency)) throw AnalyzeError("--frequency must be >= 0 (Hz)");
  if (o.dt < 0 || !std::isfinite(o.dt)) throw AnalyzeError("--dt must be >= 0 (s)");
  if (o.cluster_min < 1) throw AnalyzeError("--cluster-min must be >= 1");
  if (!(o.growth_to >= o.growth_from)) throw AnalyzeError("--growth-to must not be below --growth-from");
}

struct OutputPaths {
  fs::path csv, json, g_r, spectrum;
};

OutputPaths output_paths(const AnalyzeOptions& o, const Inputs& in) {
  OutputPaths p;
  if (!o.out.empty() && fs::path(o.out).extension() == ".csv") {
    const fs::path c(o.out);
    const fs::path dir = c.has_parent_path() ? c.parent_path() : fs::path(".");
    p.csv = c;
    p.json = dir / (c.stem().string() + ".json");
    p.g_r = dir / (c.stem().string() + "_g_r.csv");
    p.spectrum = dir / (c.stem().string() + "_interface_spectrum.csv");
  } else {
    const fs::path dir = o.out.empty() ? in.folder : fs::path(o.out);
    p.csv = dir / "analysis.csv";
    p.json = dir / "analysis.json";
    p.g_r = dir / "g_r.csv";
    p.spectrum = dir / "interface_spectrum.csv";
  }
  return p;
}

}  // namespace

AnalyzeResult analyze(const AnalyzeOptions& o) {
  // 1. Everything that can refuse the input, before any output.
  check_options(o);
  const Inputs in = locate(o);
  std::optional<Scenario> scenario;
  if (in.scenario) {
    try {
      scenario = load_scenario(in.scenario->string(), {}, nullptr, /*check_files=*/false);
    } catch (const ScenarioError& e) {
      throw AnalyzeError(e.what());
    }
  }
  std::vector<DumpFrame> frames;
  try {
    frames = read_dump(in.dump.string());
  } catch (const std::exception& e) {
    if (in.dump == fs::path(o.input) && is_scenario_file(in.dump))
      throw AnalyzeError(o.input + ": this is a scenario file, not a run folder or dump; run it first: trayseg run " +
                         o.input + " (then trayseg analyze runs/" + in.dump.stem().string() + ")");
    throw AnalyzeError(e.what());
  }
  if (frames.empty()) throw AnalyzeError(in.dump.string() + ": no frames");
  const double Lx = frames[0].Lx, Ly = frames[0].Ly;
  const std::size_t n = frames[0].discs.size();
  if (!(Lx > 0) || !(Ly > 0)) throw AnalyzeError(in.dump.string() + ": frame 0: box must have Lx, Ly > 0");
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const DumpFrame& f = frames[k];
    const std::string where = in.dump.string() + ": frame " + std::to_string(k) + " (step " + std::to_string(f.step) + ")";
    if (f.Lx != Lx || f.Ly != Ly) throw AnalyzeError(where + ": box differs from frame 0's");
    if (f.discs.size() != n)
      throw AnalyzeError(where + ": " + std::to_string(f.discs.size()) + " discs, frame 0 has " + std::to_string(n));
    for (std::size_t i = 0; i < n; ++i) {
      const double y = f.discs.y[i], r = 0.5 * f.discs.diameter[i];
      if (y < -r || y > Ly + r)
        throw AnalyzeError(where + ": disc " + std::to_string(i + 1) + " at y = " + std::to_string(y) +
                           " cm lies outside the walls [0, " + std::to_string(Ly) + "]");
    }
  }
  if (scenario && (std::fabs(scenario->Lx - Lx) > 1e-9 * Lx || std::fabs(scenario->Ly - Ly) > 1e-9 * Ly))
    std::cerr << "warning: " << in.scenario->string() << " has a " << scenario->Lx << " x " << scenario->Ly
              << " cm tray, the dump " << Lx << " x " << Ly << " cm: the dump's box is used\n";

  // Time, drive and masses.
  const double dt = scenario ? scenario->backend_dt() : o.dt;
  const double frequency =
      scenario ? (scenario->amplitude > 0 ? scenario->frequency : 0.0) : o.frequency;
  std::optional<Model> model;
  if (scenario) model = scenario->model();
  auto time_of = [&](const DumpFrame& f) {
    if (std::isfinite(f.time)) return f.time;
    return dt > 0 ? double(f.step) * dt : kNaN;
  };
  std::vector<double> times(frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) times[k] = time_of(frames[k]);

  const OutputPaths out = output_paths(o, in);
  PairCorrelationOptions gopt;
  gopt.bin_width = o.gr_bin;
  gopt.r_max = o.gr_rmax;
  ClusterOptions copt;
  copt.min_size = o.cluster_min;
  InterfaceOptions iopt;
  iopt.bin_width = o.interface_bin;

  // g(r) average: frames from --average-from, or the last half.
  std::size_t avg_first = frames.size() / 2;
  if (std::isfinite(o.average_from)) {
    avg_first = frames.size();
    for (std::size_t k = 0; k < frames.size(); ++k)
      if (std::isfinite(times[k]) && times[k] >= o.average_from) { avg_first = k; break; }
    if (avg_first == frames.size())
      throw AnalyzeError("--average-from " + std::to_string(o.average_from) + ": no frame at or after that time");
  }

  // 2. Per frame.
  std::vector<Row> rows;
  StroboscopicMSD msd(Lx);
  std::size_t msd_frames = 0;
  PairCorrelation g_mean, g_final;
  std::vector<double> spectrum_t;
  std::vector<std::vector<double>> spectra;
  ClusterStats clusters_final;
  Interface interface_final;
  const double t_first = times[0];
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const DiscState& d = frames[k].discs;
    const double t = times[k];
    Row r(kAnalysisColumns.size());
    std::size_t c = 0;
    auto num = [&](double v) { r[c++].v = v; };
    auto txt = [&](const std::string& s) { r[c++].text = s; };
    num(t);
    num(double(frames[k].step));
    std::size_t nb = 0;
    for (auto s : d.species) nb += s == 0;
    num(double(nb));
    num(double(n - nb));
    const Segregation seg = segregation_order(d, Lx, Ly);
    num(seg.order);
    num(seg.like);
    num(seg.like_shuffled);
    const StructureFactor sf = big_structure_factor(d, Lx, Ly);
    const StripePattern sp = stripe_pattern(sf, Lx);
    num(nb ? double(sp.m_star) : kNaN);
    num(nb ? sp.wavelength : kNaN);
    num(nb ? sp.Sx_peak : kNaN);
    num(nb ? double(sp.my_star) : kNaN);
    num(nb ? sp.Sy_peak : kNaN);
    txt(to_string(sp.orientation));
    const BondOrder bo = big_bond_order(d, Lx, Ly, o.psi6_cutoff);
    num(bo.global);
    num(bo.local);
    num(bo.mean_neighbours);
    PairCorrelation g;
    StructureTest st;
    if (nb > 0) {
      try {
        g = big_pair_correlation(d, Lx, Ly, gopt);
      } catch (const std::invalid_argument& e) {
        throw AnalyzeError(in.dump.string() + ": g(r): " + e.what());
      }
      st = classify_structure(g);
      try {
        if (k >= avg_first) g_mean.add(g);
      } catch (const std::invalid_argument&) {
        throw AnalyzeError(in.dump.string() + ": frame " + std::to_string(k) +
                           ": the big discs' mean diameter differs from the earlier frames' (g(r) bins in D_b)");
      }
      if (k + 1 == frames.size()) g_final = g;
    }
    num(nb ? st.first.r : kNaN);
    num(nb ? st.first.height : kNaN);
    {
      const std::size_t ks = nb ? std::size_t(std::sqrt(3.0) * g.D_b / g.bin_width) : 0;
      num(nb && ks < g.g.size() ? g.g[ks] : kNaN);
    }
    num(st.sqrt3.height > 0 ? st.sqrt3.r : kNaN);
    num(st.sqrt3.height > 0 ? st.sqrt3.height : kNaN);
    num(st.sqrt3.height > 0 ? st.sqrt3_prominence : kNaN);
    num(nb ? double(st.has_sqrt3_peak) : kNaN);
    txt(to_string(st.phase));
    // Stroboscopic MSD.
    const bool strobe = is_stroboscopic(t, t_first, frequency);
    if (strobe) {
      msd.add(d);
      ++msd_frames;
    }
    num(double(strobe));
    const MSDValue mv = msd.value();
    num(strobe ? mv.all : kNaN);
    num(strobe ? mv.big : kNaN);
    num(strobe ? mv.small : kNaN);
    if (model) {
      const auto kin = species_kinetics(d, *model);
      num(kin[0].count ? kin[0].kT : kNaN);
      num(kin[1].count ? kin[1].kT : kNaN);
    } else {
      num(kNaN);
      num(kNaN);
    }
    const ClusterStats cs = like_species_clusters(d, Lx, Ly, copt);
    num(double(cs.shaped));
    num(cs.mean_elongation);
    num(cs.cos2theta);
    num(cs.anisotropy_x);
    num(double(cs.wrapping));
    const Interface itf = layer_interface(d, Lx, Ly, iopt);
    num(itf.mean);
    num(itf.width);
    num(std::isfinite(itf.strongest_amplitude) ? double(itf.m_strongest) : kNaN);
    num(itf.strongest_amplitude);
    num(double(itf.invalid));
    if (std::isfinite(t)) {
      spectrum_t.push_back(t);
      spectra.push_back(itf.amplitude);
    }
    if (k + 1 == frames.size()) {
      clusters_final = cs;
      interface_final = itf;
    }
    rows.push_back(std::move(r));
  }

  // 3. Outputs.
  std::error_code ec;
  fs::create_directories(out.csv.parent_path().empty() ? fs::path(".") : out.csv.parent_path(), ec);
  if (ec) throw std::runtime_error(out.csv.parent_path().string() + ": cannot create the folder: " + ec.message());
  {
    std::ofstream f(out.csv);
    if (!f) throw std::runtime_error(out.csv.string() + ": cannot write");
    for (std::size_t c = 0; c < kAnalysisColumns.size(); ++c) f << (c ? "," : "") << kAnalysisColumns[c];
    f << "\n";
    for (const Row& r : rows) {
      for (std::size_t c = 0; c < r.size(); ++c) f << (c ? "," : "") << csv_cell(r[c]);
      f << "\n";
    }
    if (!f) throw std::runtime_error(out.csv.string() + ": write failed");
  }
  {
    std::ofstream f(out.g_r);
    if (!f) throw std::runtime_error(out.g_r.string() + ": cannot write");
    f << "r_over_D,r_cm,g_mean,g_mean_error,g_final,g_final_error\n";
    for (std::size_t k = 0; k < g_final.r.size(); ++k) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "%.6g,%.9g,%.9g,%.9g,%.9g,%.9g\n", g_final.r[k] / g_final.D_b,
                    g_final.r[k], g_mean.g[k], g_mean.g_error[k], g_final.g[k], g_final.g_error[k]);
      f << buf;
    }
    if (!f) throw std::runtime_error(out.g_r.string() + ": write failed");
  }
  {
    // The interface spectrum of every frame, |h_m| (cm) for m = 1..m_max:
    // the Fig. 4 scene's modulation growing (one row per frame).
    std::ofstream f(out.spectrum);
    if (!f) throw std::runtime_error(out.spectrum.string() + ": cannot write");
    const std::size_t modes = spectra.empty() ? 0 : spectra.front().size();
    f << "t";
    for (std::size_t m = 1; m <= modes; ++m) f << ",h" << m;
    f << "\n";
    for (std::size_t k = 0; k < spectra.size(); ++k) {
      f << csv_cell(Cell{spectrum_t[k], {}});
      for (double a : spectra[k]) f << "," << csv_cell(Cell{a, {}});
      f << "\n";
    }
    if (!f) throw std::runtime_error(out.spectrum.string() + ": write failed");
  }
  nlohmann::json j;
  j["input"] = o.input;
  j["dump"] = in.dump.string();
  j["scenario"] = in.scenario ? nlohmann::json(in.scenario->string()) : nlohmann::json();
  j["frames"] = frames.size();
  j["discs"] = n;
  j["Lx"] = Lx;
  j["Ly"] = Ly;
  j["D_b"] = json_number(g_final.D_b);
  j["drive_frequency"] = frequency;
  j["msd"] = {{"frames_used", msd_frames},
              {"rule", frequency > 0 ? "frames within " + exact_number(kStroboscopicTolerance) +
                                         " periods of a whole number of periods after the first frame"
                                   : std::string("no drive: every frame")},
              {"from_time", json_number(t_first)}};
  nlohmann::json fin;
  for (std::size_t c = 0; c < kAnalysisColumns.size(); ++c) {
    const Cell& cell = rows.back()[c];
    fin[kAnalysisColumns[c]] = cell.text.empty() ? json_number(cell.v) : nlohmann::json(cell.text);
  }
  j["final"] = fin;
  {
    nlohmann::json g;
    std::vector<double> rD, gm, ge, gf, gfe;
    for (std::size_t k = 0; k < g_final.r.size(); ++k) {
      rD.push_back(g_final.r[k] / g_final.D_b);
      gm.push_back(g_mean.g[k]);
      ge.push_back(g_mean.g_error[k]);
      gf.push_back(g_final.g[k]);
      gfe.push_back(g_final.g_error[k]);
    }
    auto arr = [](const std::vector<double>& v) {
      nlohmann::json a = nlohmann::json::array();
      for (double x : v) a.push_back(json_number(x));
      return a;
    };
    g["bin_width_over_D"] = o.gr_bin;
    g["average_frames"] = g_mean.frames;
    g["average_from_time"] = avg_first < times.size() ? json_number(times[avg_first]) : nlohmann::json();
    g["r_over_D"] = arr(rD);
    g["g_mean"] = arr(gm);
    g["g_mean_error"] = arr(ge);
    g["g_final"] = arr(gf);
    g["g_final_error"] = arr(gfe);
    g["classification"] = g_mean.frames ? json_structure(classify_structure(g_mean)) : nlohmann::json();
    g["final_classification"] = g_final.frames ? json_structure(classify_structure(g_final)) : nlohmann::json();
    j["g_r"] = g;
  }
  {
    const GrowthFit gf = spectra.empty() ? GrowthFit{} : fastest_growing_mode(spectrum_t, spectra, o.growth_from, o.growth_to);
    j["interface_growth"] = {
        {"m", gf.m},
        {"wavelength", gf.m > 0 ? json_number(Lx / gf.m) : nlohmann::json()},
        {"rate", gf.m > 0 ? json_number(gf.rate) : nlohmann::json()},
        {"rate_error", gf.m > 0 ? json_number(gf.rate_error) : nlohmann::json()},
        {"points", gf.points},
        {"window", {json_number(o.growth_from), json_number(o.growth_to)}},
        {"final_spectrum", [&] {
           nlohmann::json a = nlohmann::json::array();
           for (double v : interface_final.amplitude) a.push_back(json_number(v));
           return a;
         }()},
        {"big_below", interface_final.big_below}};
  }
  {
    nlohmann::json a = nlohmann::json::array();
    for (std::size_t k = 0; k < std::min<std::size_t>(10, clusters_final.clusters.size()); ++k) {
      const ClusterShape& c = clusters_final.clusters[k];
      a.push_back({{"size", c.size}, {"cx", c.cx}, {"cy", c.cy}, {"elongation", json_number(c.elongation)},
                   {"angle_deg", c.angle}, {"wraps", c.wraps}});
    }
    j["clusters_final_largest"] = a;
  }
  j["conventions"] = {
      {"order", "big discs' like-neighbour fraction (contact distance x 1.2) against shuffled labels: mixed 0, segregated 1"},
      {"m_star", "argmax_m S_x(m) of the big discs, k = 2 pi m / Lx: stripe pairs; wavelength Lx / m_star"},
      {"orientation", "perpendicular: S_x peak > S_y peak (wall cosine modes) and >= max(20, 0.05 N_b); parallel: the reverse"},
      {"g_r", "big discs, minimum image in x, clipped-annulus wall correction on the band [D_b/2, Ly - D_b/2]"},
      {"structure", "crystal: split second peak (sqrt(3) D and ~2 D) on the 1-2-1 smoothed g; liquid: first peak only; none: no first peak"},
      {"psi6", "big neighbours closer than psi6_cutoff (D_i + D_j)/2; global |<psi6>|, local <|psi6|>"},
      {"msd", "stroboscopic frames, x unwrapped by minimum image between them, from the first frame, no centre-of-mass correction"},
      {"clusters", "big-disc clusters (contact x 1.2) of >= cluster_min discs, area gyration tensor; elongation sqrt(l1/l2), size-weighted"},
      {"interface", "per ~1 cm bin, the step in y best separating the species; |h_m| = 2/n |sum (h - <h>) e^(-2 pi i m x / Lx)|"},
      {"growth", "fit of ln|h_m|(t) over the window; fastest of the modes above 3x the median final amplitude"}};
  j["options"] = {{"gr_bin", o.gr_bin}, {"gr_rmax", o.gr_rmax}, {"psi6_cutoff", o.psi6_cutoff},
                  {"interface_bin", o.interface_bin}, {"cluster_min", o.cluster_min}};
  {
    std::ofstream f(out.json);
    if (!f) throw std::runtime_error(out.json.string() + ": cannot write");
    f << j.dump(2) << "\n";
    if (!f) throw std::runtime_error(out.json.string() + ": write failed");
  }
  AnalyzeResult res;
  res.csv = out.csv.string();
  res.json = out.json.string();
  res.g_r = out.g_r.string();
  res.spectrum = out.spectrum.string();
  res.frames = frames.size();
  res.msd_frames = msd_frames;
  return res;
}

int analyze_command(const AnalyzeOptions& o) {
  try {
    const AnalyzeResult r = analyze(o);
    std::cerr << "wrote " << r.csv << " (" << r.frames << " frames, " << r.msd_frames
              << " in the stroboscopic MSD), " << r.json << ", " << r.g_r << ", " << r.spectrum << "\n";
    return kExitOk;
  } catch (const AnalyzeError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace trayseg
