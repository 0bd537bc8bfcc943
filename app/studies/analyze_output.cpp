// `trayseg analyze`'s outputs: analysis.csv, g_r.csv, interface_spectrum.csv
// and analysis.json (app/studies/analyze.hpp).
#include "app/studies/analyze_detail.hpp"

#include "app/util/format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace trayseg::analyze_detail {

std::string csv_cell(const Cell& c) {
  if (!c.text.empty()) return c.text;
  if (!std::isfinite(c.v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", c.v);
  return buf;
}

namespace {

nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json json_array(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(json_number(x));
  return a;
}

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

std::ofstream open_for_writing(const fs::path& file) {
  std::ofstream f(file);
  if (!f) throw std::runtime_error(file.string() + ": cannot write");
  return f;
}

void check_written(const std::ofstream& f, const fs::path& file) {
  if (!f) throw std::runtime_error(file.string() + ": write failed");
}

void write_analysis_csv(const fs::path& file, const std::vector<Row>& rows) {
  std::ofstream f = open_for_writing(file);
  for (std::size_t c = 0; c < kAnalysisColumns.size(); ++c) f << (c ? "," : "") << kAnalysisColumns[c];
  f << "\n";
  for (const Row& r : rows) {
    for (std::size_t c = 0; c < r.size(); ++c) f << (c ? "," : "") << csv_cell(r[c]);
    f << "\n";
  }
  check_written(f, file);
}

void write_g_r_csv(const fs::path& file, const PairCorrelation& g_mean, const PairCorrelation& g_final) {
  std::ofstream f = open_for_writing(file);
  f << "r_over_D,r_cm,g_mean,g_mean_error,g_final,g_final_error\n";
  for (std::size_t k = 0; k < g_final.r.size(); ++k) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%.6g,%.9g,%.9g,%.9g,%.9g,%.9g\n", g_final.r[k] / g_final.D_b,
                  g_final.r[k], g_mean.g[k], g_mean.g_error[k], g_final.g[k], g_final.g_error[k]);
    f << buf;
  }
  check_written(f, file);
}

// The interface spectrum of every frame, |h_m| (cm) for m = 1..m_max: the
// Fig. 4 scene's modulation growing (one row per frame).
void write_spectrum_csv(const fs::path& file, const Measured& m) {
  std::ofstream f = open_for_writing(file);
  const std::size_t modes = m.spectra.empty() ? 0 : m.spectra.front().size();
  f << "t";
  for (std::size_t k = 1; k <= modes; ++k) f << ",h" << k;
  f << "\n";
  for (std::size_t k = 0; k < m.spectra.size(); ++k) {
    f << csv_cell(Cell{m.spectrum_t[k], {}});
    for (double a : m.spectra[k]) f << "," << csv_cell(Cell{a, {}});
    f << "\n";
  }
  check_written(f, file);
}

// analysis.json's "g_r": the final and the averaged g(r), classified.
nlohmann::json g_r_json(const AnalyzeOptions& o, const Loaded& in, const Measured& m) {
  const PairCorrelation &g_final = m.g_final, &g_mean = m.g_mean;
  std::vector<double> rD, gm, ge, gf, gfe;
  for (std::size_t k = 0; k < g_final.r.size(); ++k) {
    rD.push_back(g_final.r[k] / g_final.D_b);
    gm.push_back(g_mean.g[k]);
    ge.push_back(g_mean.g_error[k]);
    gf.push_back(g_final.g[k]);
    gfe.push_back(g_final.g_error[k]);
  }
  nlohmann::json g;
  g["bin_width_over_D"] = o.gr_bin;
  g["average_frames"] = g_mean.frames;
  g["average_from_time"] =
      in.average_first < in.times.size() ? json_number(in.times[in.average_first]) : nlohmann::json();
  g["r_over_D"] = json_array(rD);
  g["g_mean"] = json_array(gm);
  g["g_mean_error"] = json_array(ge);
  g["g_final"] = json_array(gf);
  g["g_final_error"] = json_array(gfe);
  g["classification"] = g_mean.frames ? json_structure(classify_structure(g_mean)) : nlohmann::json();
  g["final_classification"] = g_final.frames ? json_structure(classify_structure(g_final)) : nlohmann::json();
  return g;
}

// analysis.json's "interface_growth": the fastest-growing interface mode.
nlohmann::json growth_json(const AnalyzeOptions& o, const Loaded& in, const Measured& m) {
  const GrowthFit gf =
      m.spectra.empty() ? GrowthFit{} : fastest_growing_mode(m.spectrum_t, m.spectra, o.growth_from, o.growth_to);
  return {{"m", gf.m},
          {"wavelength", gf.m > 0 ? json_number(in.Lx / gf.m) : nlohmann::json()},
          {"rate", gf.m > 0 ? json_number(gf.rate) : nlohmann::json()},
          {"rate_error", gf.m > 0 ? json_number(gf.rate_error) : nlohmann::json()},
          {"points", gf.points},
          {"window", {json_number(o.growth_from), json_number(o.growth_to)}},
          {"final_spectrum", json_array(m.interface_final.amplitude)},
          {"big_below", m.interface_final.big_below}};
}

// analysis.json's "clusters_final_largest": the final frame's ten largest.
nlohmann::json clusters_json(const ClusterStats& clusters) {
  nlohmann::json a = nlohmann::json::array();
  for (std::size_t k = 0; k < std::min<std::size_t>(10, clusters.clusters.size()); ++k) {
    const ClusterShape& c = clusters.clusters[k];
    a.push_back({{"size", c.size}, {"cx", c.cx}, {"cy", c.cy}, {"elongation", json_number(c.elongation)},
                 {"angle_deg", c.angle}, {"wraps", c.wraps}});
  }
  return a;
}

std::string stripe_convention() {
  const StripeProfileOptions p;
  return "big-rich bands of the big number fraction along x (full height, " + exact_number(p.bin_width) +
         " cm bins, periodic Gaussian smoothing sd " + exact_number(p.smoothing) +
         " cm), between crossings of N_b/N; bands narrower than " + exact_number(p.min_band_width) + " cm or below " +
         exact_number(p.significance) +
         " binomial standard errors merge into their neighbours; stripe pairs, beside m_star";
}

}  // namespace

void write_tables(const OutputPaths& out, const Measured& m) {
  std::error_code ec;
  fs::create_directories(out.csv.parent_path().empty() ? fs::path(".") : out.csv.parent_path(), ec);
  if (ec) throw std::runtime_error(out.csv.parent_path().string() + ": cannot create the folder: " + ec.message());
  write_analysis_csv(out.csv, m.rows);
  write_g_r_csv(out.g_r, m.g_mean, m.g_final);
  write_spectrum_csv(out.spectrum, m);
}

// stationarity() of the frames' stripe counts and order_cg: the frames of
// known time, and with a drive only the stroboscopic ones (one phase of the
// drive, as the MSD).
nlohmann::json stationarity_json(const AnalyzeOptions& o, const Measured& m) {
  const auto column = [](const char* name) {
    return std::size_t(std::find(kAnalysisColumns.begin(), kAnalysisColumns.end(), name) - kAnalysisColumns.begin());
  };
  const std::size_t ct = column("t"), cs = column("stroboscopic"), cn = column("stripe_count_rs"),
                    co = column("order_cg");
  StationarySeries series;
  for (const Row& r : m.rows)
    if (r[cs].v == 1 && std::isfinite(r[cn].v)) series.add(r[ct].v, int(r[cn].v), r[co].v);
  StationarityOptions so;
  so.window = o.stationary_window;
  const Stationarity s = series.result(so);
  return {{"stationary", s.stationary},
          {"since", json_number(s.since)},
          {"stripe_count", s.count},
          {"share_at_count", s.share},
          {"order_cg_mean", s.order_mean},
          {"order_cg_change", s.order_change},
          {"reason", s.reason},
          {"frames", series.size()},
          {"rule", "the earliest frame t_s from which to the last frame (at least window s) the stripe count equals "
                   "its most frequent value in at least agreement of the frames, starting at that value, and "
                   "mean order_cg changes by at most order_drift between the halves; stroboscopic frames"},
          {"window", so.window},
          {"agreement", so.agreement},
          {"order_drift", so.order_drift}};
}

nlohmann::json analysis_json(const AnalyzeOptions& o, const Loaded& in, const Measured& m) {
  nlohmann::json j;
  j["input"] = o.input;
  j["dump"] = in.where.dump.string();
  j["scenario"] = in.where.scenario ? nlohmann::json(in.where.scenario->string()) : nlohmann::json();
  j["frames"] = in.frames.size();
  j["discs"] = in.discs;
  j["Lx"] = in.Lx;
  j["Ly"] = in.Ly;
  j["D_b"] = json_number(m.g_final.D_b);
  j["drive_frequency"] = in.frequency;
  j["msd"] = {{"frames_used", m.msd_frames},
              {"rule", in.frequency > 0 ? "frames within " + exact_number(kStroboscopicTolerance) +
                                              " periods of a whole number of periods after the first frame"
                                        : std::string("no drive: every frame")},
              {"from_time", json_number(in.times[0])}};
  nlohmann::json fin;
  for (std::size_t c = 0; c < kAnalysisColumns.size(); ++c) {
    const Cell& cell = m.rows.back()[c];
    fin[kAnalysisColumns[c]] = cell.text.empty() ? json_number(cell.v) : nlohmann::json(cell.text);
  }
  j["final"] = fin;
  j["g_r"] = g_r_json(o, in, m);
  j["interface_growth"] = growth_json(o, in, m);
  j["clusters_final_largest"] = clusters_json(m.clusters_final);
  j["bands_final"] = nlohmann::json::array();
  for (const Band& b : m.profile_final.bands)
    j["bands_final"].push_back({{"start", b.start}, {"width", b.width}, {"species", b.big ? "big" : "small"},
                                {"peak", b.peak}, {"peak_standard_errors", json_number(b.peak_error)}});
  j["stationarity"] = stationarity_json(o, m);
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
      {"growth", "fit of ln|h_m|(t) over the window; fastest of the modes above 3x the median final amplitude"},
      {"order_cg", "composition variance of cells of " + exact_number(CoarseSegregationOptions{}.cell) +
                       " D_b against its value for labels at random (0) and for pure cells (1)"},
      {"order_cut", "as order, with one neighbour cut-off " + exact_number(SegregationOptions{}.neighbour_factor) +
                        " D_b for every pair (a diagnostic of order's size bias)"},
      {"stripe_count_rs", stripe_convention()}};
  j["options"] = {{"gr_bin", o.gr_bin}, {"gr_rmax", o.gr_rmax}, {"psi6_cutoff", o.psi6_cutoff},
                  {"interface_bin", o.interface_bin}, {"cluster_min", o.cluster_min},
                  {"stripe_bin", StripeProfileOptions{}.bin_width}, {"stripe_smoothing", StripeProfileOptions{}.smoothing},
                  {"stripe_min_band_width", StripeProfileOptions{}.min_band_width},
                  {"stripe_significance", StripeProfileOptions{}.significance},
                  {"order_cg_cell", CoarseSegregationOptions{}.cell}};
  return j;
}

void write_json(const fs::path& file, const nlohmann::json& j) {
  std::ofstream f = open_for_writing(file);
  f << j.dump(2) << "\n";
  check_written(f, file);
}

}  // namespace trayseg::analyze_detail
