#include "app/studies/analyze.hpp"

#include "app/driver/run.hpp"
#include "app/io/dump.hpp"
#include "app/io/scenario.hpp"
#include "app/studies/analyze_detail.hpp"
#include "app/studies/frame_measures.hpp"
#include "physics/analysis/analysis.hpp"

#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

namespace trayseg {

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
// interface_m (mode); interface_amplitude (cm); interface_invalid_bins (bins);
// then (added at the end, so that older readers keep their columns) order_cg
// (coarse-grained order parameter, 1), order_cut (the order parameter with
// one cut-off 1.2 D_b for every pair, 1: a diagnostic of the size bias of
// "order"), stripe_count_rs (big-rich bands of the real-space profile: stripe
// pairs), big_band_mean, big_band_min, big_band_max, small_band_mean,
// small_band_min, small_band_max (band widths, cm; empty without bands),
// bands (every band from x = 0 on: "b" big-rich or "s" small-rich, then its
// width in cm, space-separated; empty without bands).
const std::vector<std::string> kAnalysisColumns = {
    "t", "step", "n_big", "n_small", "order", "like", "like_shuffled", "m_star", "wavelength",
    "Sx_peak", "my_star", "Sy_peak", "orientation", "psi6_global", "psi6_local", "psi6_neighbours",
    "g_peak1_r", "g_peak1", "g_at_sqrt3", "g_sqrt3_r", "g_sqrt3", "g_sqrt3_prominence", "sqrt3_peak",
    "structure",
    "stroboscopic", "msd", "msd_big", "msd_small", "kT_big", "kT_small", "clusters",
    "cluster_elongation", "cluster_cos2theta", "cluster_anisotropy_x", "clusters_wrapping",
    "interface_mean", "interface_width", "interface_m", "interface_amplitude",
    "interface_invalid_bins", "order_cg", "order_cut", "stripe_count_rs", "big_band_mean",
    "big_band_min", "big_band_max", "small_band_mean", "small_band_min", "small_band_max", "bands"};

namespace {

using namespace analyze_detail;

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
  positive("--stationary-window", o.stationary_window);
  if (o.frequency < 0 || !std::isfinite(o.frequency)) throw AnalyzeError("--frequency must be >= 0 (Hz)");
  if (o.dt < 0 || !std::isfinite(o.dt)) throw AnalyzeError("--dt must be >= 0 (s)");
  if (o.cluster_min < 1) throw AnalyzeError("--cluster-min must be >= 1");
  if (!(o.growth_to >= o.growth_from)) throw AnalyzeError("--growth-to must not be below --growth-from");
}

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

// The dump's frames, checked: one box, one disc count, discs between the walls.
std::vector<DumpFrame> read_frames(const AnalyzeOptions& o, const Inputs& in) {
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
  return frames;
}

// Everything that can refuse the input, before any output.
Loaded load(const AnalyzeOptions& o) {
  check_options(o);
  Loaded in;
  in.where = locate(o);
  std::optional<Scenario> scenario;
  if (in.where.scenario) {
    try {
      scenario = load_scenario(in.where.scenario->string(), {}, nullptr, /*check_files=*/false);
    } catch (const ScenarioError& e) {
      throw AnalyzeError(e.what());
    }
  }
  in.frames = read_frames(o, in.where);
  in.Lx = in.frames[0].Lx;
  in.Ly = in.frames[0].Ly;
  in.discs = in.frames[0].discs.size();
  const double Lx = in.Lx, Ly = in.Ly;
  if (scenario && (std::fabs(scenario->Lx - Lx) > 1e-9 * Lx || std::fabs(scenario->Ly - Ly) > 1e-9 * Ly))
    std::cerr << "warning: " << in.where.scenario->string() << " has a " << scenario->Lx << " x " << scenario->Ly
              << " cm tray, the dump " << Lx << " x " << Ly << " cm: the dump's box is used\n";

  // Time, drive and masses.
  const double dt = scenario ? scenario->backend_dt() : o.dt;
  in.frequency = scenario ? (scenario->amplitude > 0 ? scenario->frequency : 0.0) : o.frequency;
  if (scenario) in.model = scenario->model();
  in.times.resize(in.frames.size());
  for (std::size_t k = 0; k < in.frames.size(); ++k) {
    const DumpFrame& f = in.frames[k];
    in.times[k] = std::isfinite(f.time) ? f.time : dt > 0 ? double(f.step) * dt : kNaN;
  }

  // g(r) average: frames from --average-from, or the last half.
  const std::size_t nf = in.frames.size();
  in.average_first = nf / 2;
  if (std::isfinite(o.average_from)) {
    in.average_first = nf;
    for (std::size_t k = 0; k < nf; ++k)
      if (std::isfinite(in.times[k]) && in.times[k] >= o.average_from) { in.average_first = k; break; }
    if (in.average_first == nf)
      throw AnalyzeError("--average-from " + std::to_string(o.average_from) + ": no frame at or after that time");
  }
  return in;
}

// Fills a row of analysis.csv cell by cell, in the order of kAnalysisColumns.
struct RowWriter {
  Row row = Row(kAnalysisColumns.size());
  std::size_t c = 0;
  void num(double v) { row[c++].v = v; }
  void txt(const std::string& s) { row[c++].text = s; }
};

// The measures of frame k that trayseg.analyze shares (frame_measures.hpp).
FrameMeasures frame_measures(const AnalyzeOptions& o, const Loaded& in, std::size_t k) {
  FrameOptions fo;
  fo.psi6_cutoff = o.psi6_cutoff;
  fo.g_r.bin_width = o.gr_bin;
  fo.g_r.r_max = o.gr_rmax;
  try {
    return measure_frame(in.frames[k].discs, in.Lx, in.Ly, in.model ? &*in.model : nullptr, fo);
  } catch (const std::invalid_argument& e) {
    // check_options has passed: only g(r) refuses a frame (Ly not larger than D_b, no bin below Lx/2).
    throw AnalyzeError(in.where.dump.string() + ": g(r): " + e.what());
  }
}

// order .. orientation.
void order_and_stripes(const FrameMeasures& f, RowWriter& r) {
  for (double v : {f.segregation.order, f.segregation.like, f.segregation.like_shuffled, f.m_star(), f.wavelength(),
                   f.Sx_peak(), f.my_star(), f.Sy_peak()})
    r.num(v);
  r.txt(to_string(f.stripes.orientation));
}

// psi6_global .. structure; frame k's g(r) into the average and the final one.
void local_structure(const Loaded& in, std::size_t k, const FrameMeasures& f, RowWriter& r, Measured& m) {
  for (double v : {f.bond_order.global, f.bond_order.local, f.bond_order.mean_neighbours}) r.num(v);
  if (f.big > 0) {
    try {
      if (k >= in.average_first) m.g_mean.add(f.g);
    } catch (const std::invalid_argument&) {
      throw AnalyzeError(in.where.dump.string() + ": frame " + std::to_string(k) +
                         ": the big discs' mean diameter differs from the earlier frames' (g(r) bins in D_b)");
    }
    if (k + 1 == in.frames.size()) m.g_final = f.g;
  }
  for (double v : {f.g_peak1_r(), f.g_peak1(), f.g_at_sqrt3(), f.g_sqrt3_r(), f.g_sqrt3(), f.g_sqrt3_prominence(),
                   f.sqrt3_peak()})
    r.num(v);
  r.txt(to_string(f.structure.phase));
}

// stroboscopic .. kT_small.
void motion(const Loaded& in, std::size_t k, const FrameMeasures& f, StroboscopicMSD& msd, RowWriter& r,
            Measured& m) {
  const bool strobe = is_stroboscopic(in.times[k], in.times[0], in.frequency);
  if (strobe) {
    msd.add(in.frames[k].discs);
    ++m.msd_frames;
  }
  r.num(double(strobe));
  const MSDValue mv = msd.value();
  r.num(strobe ? mv.all : kNaN);
  r.num(strobe ? mv.big : kNaN);
  r.num(strobe ? mv.small : kNaN);
  r.num(f.kT(0));
  r.num(f.kT(1));
}

// clusters .. interface_invalid_bins; the interface spectrum of frame k.
void clusters_and_interface(const AnalyzeOptions& o, const Loaded& in, std::size_t k, RowWriter& r, Measured& m) {
  const DiscState& d = in.frames[k].discs;
  ClusterOptions copt;
  copt.min_size = o.cluster_min;
  const ClusterStats cs = like_species_clusters(d, in.Lx, in.Ly, copt);
  r.num(double(cs.shaped));
  r.num(cs.mean_elongation);
  r.num(cs.cos2theta);
  r.num(cs.anisotropy_x);
  r.num(double(cs.wrapping));
  InterfaceOptions iopt;
  iopt.bin_width = o.interface_bin;
  const Interface itf = layer_interface(d, in.Lx, in.Ly, iopt);
  r.num(itf.mean);
  r.num(itf.width);
  r.num(std::isfinite(itf.strongest_amplitude) ? double(itf.m_strongest) : kNaN);
  r.num(itf.strongest_amplitude);
  r.num(double(itf.invalid));
  if (std::isfinite(in.times[k])) {
    m.spectrum_t.push_back(in.times[k]);
    m.spectra.push_back(itf.amplitude);
  }
  if (k + 1 == in.frames.size()) {
    m.clusters_final = cs;
    m.interface_final = itf;
  }
}

// order_cg .. bands.
void stripe_measures(const Loaded& in, std::size_t k, RowWriter& r, Measured& m) {
  const DiscState& d = in.frames[k].discs;
  r.num(coarse_segregation(d, in.Lx, in.Ly).order);
  {
    SegregationOptions so;
    const auto big = [&] {
      double s = 0, c = 0;
      for (std::size_t i = 0; i < d.size(); ++i)
        if (d.species[i] == 0) { s += d.diameter[i]; c += 1; }
      return c > 0 ? s / c : 1.0;
    }();
    so.cutoff = so.neighbour_factor * big;
    r.num(segregation_order(d, in.Lx, in.Ly, so).order);
  }
  const StripeProfile p = stripe_profile(d, in.Lx);
  r.num(double(p.count));
  for (double v : {p.big_mean, p.big_min, p.big_max, p.small_mean, p.small_min, p.small_max}) r.num(v);
  std::string bands;
  for (const Band& b : p.bands) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%s%.2f", bands.empty() ? "" : " ", b.big ? "b" : "s", b.width);
    bands += buf;
  }
  if (bands.empty()) r.num(kNaN);
  else r.txt(bands);
  if (k + 1 == in.frames.size()) m.profile_final = p;
}

// Every frame's row, and what the outputs take from the frames.
Measured measure(const AnalyzeOptions& o, const Loaded& in) {
  Measured m;
  StroboscopicMSD msd(in.Lx);
  for (std::size_t k = 0; k < in.frames.size(); ++k) {
    const FrameMeasures f = frame_measures(o, in, k);
    RowWriter r;
    r.num(in.times[k]);
    r.num(double(in.frames[k].step));
    r.num(double(f.big));
    r.num(double(f.small));
    order_and_stripes(f, r);
    local_structure(in, k, f, r, m);
    motion(in, k, f, msd, r, m);
    clusters_and_interface(o, in, k, r, m);
    stripe_measures(in, k, r, m);
    m.rows.push_back(std::move(r.row));
  }
  return m;
}

}  // namespace

AnalyzeResult analyze(const AnalyzeOptions& o) {
  const Loaded in = load(o);
  const OutputPaths out = output_paths(o, in.where);
  const Measured m = measure(o, in);
  write_tables(out, m);
  write_json(out.json, analysis_json(o, in, m));
  AnalyzeResult res;
  res.csv = out.csv.string();
  res.json = out.json.string();
  res.g_r = out.g_r.string();
  res.spectrum = out.spectrum.string();
  res.frames = in.frames.size();
  res.msd_frames = m.msd_frames;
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
