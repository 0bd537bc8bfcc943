#include "app/studies/sweep.hpp"

#include "physics/analysis/analysis.hpp"
#include "app/io/dump.hpp"
#include "physics/analysis/moments.hpp"
#include "render/renderer.hpp"
#include "app/driver/backend_factory.hpp"
#include "app/driver/run.hpp"
#include "app/driver/run_observers.hpp"
#include "app/io/output_folder.hpp"
#include "app/io/summary.hpp"
#include "app/setup/initial_state.hpp"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

extern char** environ;

namespace trayseg {

namespace fs = std::filesystem;

namespace {

struct Axis {
  std::string key;
  std::vector<std::string> values;
};

struct Point {
  std::vector<std::size_t> index;  // per axis
  std::vector<std::string> sets;   // key=value of this point (the grid's values)
  std::vector<std::string> run_sets;  // key=value its run gets (sets, or with --from the continuation's)
  std::string name;                // pNNN
  std::string refused;             // why the scenario check refuses it ("" = accepted)
};

struct Classified {
  std::string status;  // completed / failed / missing
  std::string cls;     // M, LS, CS, G, or "" when not classified
  double order = NAN, msd = NAN, sqrt3 = NAN, psi6 = NAN, wall = NAN, t_end = NAN;
  double Sx = NAN, Sy = NAN, S_threshold = NAN;  // stripe_pattern peaks and significance threshold (1)
  double order_cg = NAN, big_band_mean = NAN;   // coarse_segregation (1), mean big-rich band width (cm)
  int m_star = 0, stripe_count_rs = 0;
  bool stationary = false;          // stationarity() of the run's stroboscopic frames
  double stationary_since = NAN;    // (s); NaN when not stationary
  std::string orientation = "none", structure = "none";
  DiscState final_state;
  Model model;
  bool have_state = false;
};

Axis parse_axis(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw ScenarioError("--grid '" + text + "': expected key=v1,v2,... (for example species.small.area_fraction=0.1,0.2)");
  Axis a;
  a.key = text.substr(0, eq);
  std::stringstream ss(text.substr(eq + 1));
  for (std::string v; std::getline(ss, v, ',');) {
    if (v.empty()) throw ScenarioError("--grid '" + text + "': empty value");
    a.values.push_back(v);
  }
  return a;
}

// The grid's points, the first axis varying fastest: point i has index
// (i / stride_k) mod n_k on axis k.
std::vector<Point> make_points(const std::vector<Axis>& axes) {
  std::size_t total = 1;
  for (const Axis& a : axes) total *= a.values.size();
  std::vector<Point> pts(total);
  for (std::size_t i = 0; i < total; ++i) {
    std::size_t rest = i;
    for (const Axis& a : axes) {
      const std::size_t v = rest % a.values.size();
      rest /= a.values.size();
      pts[i].index.push_back(v);
      pts[i].sets.push_back(a.key + "=" + a.values[v]);
    }
    pts[i].run_sets = pts[i].sets;
    char buf[24];  // "p" + up to 20 digits
    std::snprintf(buf, sizeof buf, "p%03zu", i);
    pts[i].name = buf;
  }
  return pts;
}

std::string point_status(const fs::path& dir) {
  std::ifstream f(dir / "summary.json");
  if (!f) return "missing";
  try {
    const auto j = nlohmann::json::parse(f);
    return j.value("status", std::string("unknown"));
  } catch (const std::exception&) {
    return "unreadable";
  }
}

pid_t spawn_run(const std::string& exe, const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

Classified classify(const fs::path& dir, const SweepOptions& o) {
  Classified c;
  c.status = point_status(dir);
  if (c.status != "completed") return c;
  const Scenario s = load_scenario((dir / "scenario.toml").string(), {}, nullptr, /*check_files=*/false);
  c.model = s.model();
  {
    std::ifstream f(dir / "summary.json");
    const auto j = nlohmann::json::parse(f);
    c.wall = j.value("wall_time", NAN);
  }
  const std::vector<DumpFrame> frames = read_dump((dir / "dump.lammpstrj").string());
  if (frames.empty()) return c;
  const DumpFrame& last = frames.back();
  c.t_end = last.time;
  c.final_state = last.discs;
  c.have_state = true;
  c.order = segregation_order(last.discs, s.Lx, s.Ly).order;
  c.order_cg = coarse_segregation(last.discs, s.Lx, s.Ly).order;
  const StripeProfile rs = stripe_profile(last.discs, s.Lx);
  c.stripe_count_rs = rs.count;
  c.big_band_mean = rs.big_mean;
  const StripePattern sp = stripe_pattern(big_structure_factor(last.discs, s.Lx, s.Ly), s.Lx);
  c.m_star = sp.m_star;
  c.orientation = to_string(sp.orientation);
  c.Sx = sp.Sx_peak;
  c.Sy = sp.Sy_peak;
  c.S_threshold = sp.threshold;
  c.psi6 = big_bond_order(last.discs, s.Lx, s.Ly).local;
  // Window frames: g(r) summed; MSD over the stroboscopic ones (analysis.hpp).
  const double drive = s.amplitude > 0 ? s.frequency : 0.0;  // (Hz); 0: no drive
  PairCorrelation g;
  bool have_g = false;
  StroboscopicMSD msd(s.Lx);
  StationarySeries series;
  for (const DumpFrame& f : frames)
    if (is_stroboscopic(f.time, frames.front().time, drive))
      series.add(f.time, stripe_profile(f.discs, s.Lx).count, coarse_segregation(f.discs, s.Lx, s.Ly).order);
  StationarityOptions so;
  so.window = o.stationary_window;
  const Stationarity stat = series.result(so);
  c.stationary = stat.stationary;
  c.stationary_since = stat.since;
  for (const DumpFrame& f : frames) {
    if (f.time < last.time - o.window - 1e-9) continue;
    const PairCorrelation gf = big_pair_correlation(f.discs, s.Lx, s.Ly);
    if (have_g) g.add(gf); else { g = gf; have_g = true; }
    if (is_stroboscopic(f.time, frames.front().time, drive)) msd.add(f.discs);
  }
  const StructureTest st = classify_structure(g);
  c.structure = to_string(st.phase);
  c.sqrt3 = st.has_sqrt3_peak ? st.sqrt3.height : 0.0;
  const double Db = s.big.diameter;
  c.msd = msd.samples() >= 2 ? msd.value().big / (Db * Db) : NAN;
  c.cls = phase_class({c.order_cg, c.stripe_count_rs, c.msd, st.has_sqrt3_peak}, o);
  return c;
}

}  // namespace

std::string phase_class(const PhaseMeasures& m, const SweepOptions& o) {
  const bool striped = m.stripe_count_rs >= 1 && m.order_cg >= o.order_cg_segregated;
  if (!striped && std::isfinite(m.msd) && m.msd < o.msd_glass) return "G";
  if (!striped) return "M";
  return m.sqrt3_peak ? "CS" : "LS";
}

namespace {

// With a run.seed axis: one row per setting of the other axes, the seeds'
// completed points pooled (mean, standard deviation, standard error of the
// order parameter, the stripe count m* and S_x(m*); the m* and class tallies).
void write_ensemble(const fs::path& file, const std::vector<Axis>& axes, const std::vector<Point>& pts,
                    const std::vector<Classified>& res, std::size_t seed_axis) {
  std::map<std::vector<std::size_t>, std::vector<std::size_t>> groups;  // other axes' indices -> points
  for (std::size_t i = 0; i < pts.size(); ++i) {
    std::vector<std::size_t> key = pts[i].index;
    key.erase(key.begin() + std::ptrdiff_t(seed_axis));
    groups[key].push_back(i);
  }
  std::ofstream csv(file);
  for (std::size_t k = 0; k < axes.size(); ++k)
    if (k != seed_axis) csv << axes[k].key << ",";
  csv << "seeds,completed,order_mean,order_sd,order_sem,m_star_mean,m_star_sd,m_star_sem,m_star_tally,"
         "Sx_peak_mean,Sx_peak_sem,class_tally,order_cg_mean,order_cg_sem,stripe_count_rs_mean,stripe_count_rs_sem,"
         "stripe_count_rs_tally,stationary_seeds\n";
  for (const auto& [key, members] : groups) {
    std::vector<double> order, mstar, sx, cg, rs;
    std::map<int, int> mtally, rtally;
    std::map<std::string, int> ctally;
    int stationary = 0;
    for (std::size_t i : members) {
      const Classified& c = res[i];
      if (c.status != "completed" || !c.have_state) continue;
      order.push_back(c.order);
      mstar.push_back(double(c.m_star));
      sx.push_back(c.Sx);
      ++mtally[c.m_star];
      cg.push_back(c.order_cg);
      rs.push_back(double(c.stripe_count_rs));
      ++rtally[c.stripe_count_rs];
      ++ctally[c.cls.empty() ? "-" : c.cls];
      stationary += c.stationary ? 1 : 0;
    }
    std::size_t a = 0;
    for (std::size_t k = 0; k < axes.size(); ++k)
      if (k != seed_axis) csv << axes[k].values[key[a++]] << ",";
    const Moments o = moments(order), m = moments(mstar), x = moments(sx), g = moments(cg), r = moments(rs);
    std::string mt, ct, rt;
    for (const auto& [v, count] : mtally) mt += (mt.empty() ? "" : " ") + std::to_string(v) + ":" + std::to_string(count);
    for (const auto& [v, count] : rtally) rt += (rt.empty() ? "" : " ") + std::to_string(v) + ":" + std::to_string(count);
    for (const auto& [v, count] : ctally) ct += (ct.empty() ? "" : " ") + v + ":" + std::to_string(count);
    char buf[320];
    std::snprintf(buf, sizeof buf, "%zu,%zu,%.4g,%.3g,%.3g,%.4g,%.3g,%.3g,%s,%.4g,%.3g,%s", members.size(), o.n,
                  o.mean, o.sd, o.sem, m.mean, m.sd, m.sem, mt.c_str(), x.mean, x.sem, ct.c_str());
    csv << buf;
    std::snprintf(buf, sizeof buf, ",%.4g,%.3g,%.4g,%.3g,%s,%d\n", g.mean, g.sem, r.mean, r.sem, rt.c_str(),
                  stationary);
    csv << buf;
  }
}

void write_montage(const fs::path& file, const std::vector<Axis>& axes, const std::vector<Point>& pts,
                   const std::vector<Classified>& res) {
  const int thumb_w = 320;
  int thumb_h = 0;
  for (const auto& c : res)
    if (c.have_state) thumb_h = std::max(thumb_h, int(std::lround(thumb_w * c.model.Ly / c.model.Lx)));
  if (thumb_h == 0) return;
  const std::size_t nx = axes[0].values.size(), ny = axes.size() > 1 ? axes[1].values.size() : 1;
  const int label_h = 26, margin_l = 90, margin_b = 60, margin_t = 40, pad = 12;
  const int cell_w = thumb_w + pad, cell_h = thumb_h + label_h + pad;
  cv::Mat img(margin_t + int(ny) * cell_h + margin_b, margin_l + int(nx) * cell_w + pad, CV_8UC3,
              cv::Scalar(255, 255, 255));
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::size_t ix = pts[i].index[0], iy = axes.size() > 1 ? pts[i].index[1] : 0;
    // Second axis upwards, as a phase diagram.
    const int x0 = margin_l + int(ix) * cell_w, y0 = margin_t + int(ny - 1 - iy) * cell_h;
    const Classified& c = res[i];
    std::string label = pts[i].name + "  " + (c.cls.empty() ? c.status : c.cls);
    if (!c.cls.empty()) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "  m*=%d  bands %d  cg %.2f", c.m_star, c.stripe_count_rs, c.order_cg);
      label += buf;
    }
    cv::putText(img, label, {x0, y0 + 18}, font, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    if (!c.have_state) continue;
    RenderOptions ro;
    ro.pixels_per_cm = double(thumb_w) / c.model.Lx;
    ro.overlay = false;
    cv::Mat frame = render_frame(c.final_state, c.model, c.t_end, ro), small;
    cv::resize(frame, small, cv::Size(thumb_w, thumb_h), 0, 0, cv::INTER_AREA);
    small.copyTo(img(cv::Rect(x0, y0 + label_h, thumb_w, thumb_h)));
  }
  for (std::size_t v = 0; v < nx; ++v)
    cv::putText(img, axes[0].values[v], {margin_l + int(v) * cell_w + thumb_w / 2 - 20, int(margin_t + ny * cell_h + 22)},
                font, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, axes[0].key, {margin_l, int(margin_t + ny * cell_h + 48)}, font, 0.6, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  if (axes.size() > 1) {
    for (std::size_t v = 0; v < ny; ++v)
      cv::putText(img, axes[1].values[v], {8, margin_t + int(ny - 1 - v) * cell_h + label_h + thumb_h / 2}, font, 0.6,
                  cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(img, axes[1].key + " (rows)", {8, 24}, font, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  write_png(file.string(), img);
}

// --from: each point continues the completed point of the sweep in
// o.from with the same values on that sweep's axes, from its last frame
// (init.kind = "file", init.file = that point's folder). Its area
// fractions must then be the dump's (initial_state.cpp checks), and grid
// keys init.* label the point without reaching its run. Values the
// previous sweep has no completed point for, or that name several of its
// points, are bad input; a point it refused is refused here too.
void continue_from(const SweepOptions& o, std::vector<Point>& pts) {
  const fs::path from(o.from);
  nlohmann::json old;
  try {
    std::ifstream f(from / "sweep.json");
    if (!f) throw std::runtime_error("no sweep.json");
    old = nlohmann::json::parse(f);
  } catch (const std::exception&) {
    throw ScenarioError("--from " + from.string() + ": holds no sweep.json of a sweep; give the folder of a sweep");
  }
  const auto value_of = [](const std::string& kv) { return kv.substr(kv.find('=') + 1); };
  const auto key_of = [](const std::string& kv) { return kv.substr(0, kv.find('=')); };
  // The same value: the same text, or the same number ("0.4" and "0.40").
  const auto same = [](const std::string& a, const std::string& b) {
    if (a == b) return true;
    char *ea = nullptr, *eb = nullptr;
    const double x = std::strtod(a.c_str(), &ea), y = std::strtod(b.c_str(), &eb);
    return ea != a.c_str() && *ea == 0 && eb != b.c_str() && *eb == 0 && x == y;
  };
  const Scenario here = load_scenario(o.scenario, o.overrides, nullptr, /*check_files=*/false);
  const nlohmann::json old_points = old.value("points", nlohmann::json::array());
  // The previous grid's keys: a point is matched on those of its values
  // (an axis the previous sweep did not have, run.seed say, is free).
  std::vector<std::string> old_keys;
  for (const auto& g : old.value("identity", nlohmann::json::object()).value("grid", std::vector<std::string>()))
    old_keys.push_back(key_of(g));
  for (Point& p : pts) {
    std::vector<std::string> shared;
    for (const auto& kv : p.sets)
      if (std::find(old_keys.begin(), old_keys.end(), key_of(kv)) != old_keys.end()) shared.push_back(kv);
    std::string where;
    for (const auto& kv : shared) where += (where.empty() ? "" : ", ") + kv;
    if (shared.empty())
      throw ScenarioError("--from " + from.string() + ": the --grid shares no key with that sweep's grid; give "
                          "the values of its axes to continue");
    std::vector<const nlohmann::json*> matches;
    for (const auto& q : old_points) {
      const auto qs = q.value("set", std::vector<std::string>());
      const bool all = std::all_of(shared.begin(), shared.end(), [&](const std::string& kv) {
        return std::any_of(qs.begin(), qs.end(), [&](const std::string& x) {
          return key_of(x) == key_of(kv) && same(value_of(x), value_of(kv));
        });
      });
      if (all) matches.push_back(&q);
    }
    if (matches.empty())
      throw ScenarioError("--from " + from.string() + ": its sweep has no point with " + where +
                          "; give a --grid of values that sweep ran");
    if (matches.size() > 1)
      throw ScenarioError("--from " + from.string() + ": " + where + " names " + std::to_string(matches.size()) +
                          " of its points; give a --grid value for each of its axes");
    const nlohmann::json* match = matches.front();
    const std::string name = match->value("name", std::string());
    if (!match->value("refused", std::string()).empty()) {
      p.refused = "refused in the --from sweep (" + name + ")";
      continue;
    }
    const fs::path dir = from / name;
    const std::string status = point_status(dir);
    if (status != "completed")
      throw ScenarioError("--from " + from.string() + ": its point " + name + " (" + where + ") is " + status +
                          ", not completed; complete that sweep first (its own command again) or leave the value "
                          "out of --grid");
    const Scenario prev = load_scenario((dir / "scenario.toml").string(), {}, nullptr, /*check_files=*/false);
    if (prev.Lx != here.Lx || prev.Ly != here.Ly)
      throw ScenarioError("--from " + from.string() + ": its point " + name + " has a " + toml_number(prev.Lx) +
                          " x " + toml_number(prev.Ly) + " cm tray, this sweep's is " + toml_number(here.Lx) +
                          " x " + toml_number(here.Ly) + " cm");
    const double periods = prev.duration * prev.frequency;
    if (prev.amplitude > 0 && std::abs(periods - std::round(periods)) > 1e-6)
      std::cerr << "warning: --from: " << name << " ended at " << toml_number(prev.duration) << " s, "
                << short_number(periods) << " drive periods; point " << p.name
                << " starts the drive at phase 0, so the tray's velocity jumps there\n";
    p.run_sets.clear();
    for (const auto& kv : p.sets)
      if (key_of(kv).rfind("init.", 0) != 0) p.run_sets.push_back(kv);
    p.run_sets.push_back("init.kind=\"file\"");
    p.run_sets.push_back("init.file=\"" + fs::absolute(dir).lexically_normal().string() + "\"");
    std::uint64_t seed = here.seed;
    for (const auto& kv : p.sets)
      if (key_of(kv) == "run.seed") seed = std::strtoull(value_of(kv).c_str(), nullptr, 10);
    if (seed == prev.seed)
      std::cerr << "warning: --from: point " << p.name << " continues " << name << " with its run.seed " << seed
                << ", so its noise repeats that run's from step 0; give another run.seed\n";
  }
}

// The sweep checked before anything runs: its grid, its points and what
// identifies it in sweep.json. Throws ScenarioError for bad input.
struct Plan {
  fs::path out;
  std::vector<Axis> axes;
  std::vector<Point> pts;
  nlohmann::ordered_json identity;
};

Plan plan_sweep(const SweepOptions& o) {
  Plan plan;
  plan.out = o.out.empty() ? fs::path("runs") / ("sweep_" + fs::path(o.scenario).stem().string()) : fs::path(o.out);
  const fs::path& out = plan.out;
  if (o.grid.empty()) throw ScenarioError("--grid: at least one axis key=v1,v2,... is needed");
  for (const auto& g : o.grid) plan.axes.push_back(parse_axis(g));
  plan.pts = make_points(plan.axes);
  // Every point is checked before anything runs. A point whose values are
  // valid one by one but not together (an area fraction that cannot be
  // packed, say) is reported and left out; if every point is refused, so
  // is the sweep. A value wrong on its own (a typo) stops the sweep.
  if (!o.from.empty()) continue_from(o, plan.pts);
  std::size_t accepted = 0;
  std::string first_error;
  for (Point& p : plan.pts) {
    if (!p.refused.empty()) continue;  // refused in the --from sweep
    std::vector<std::string> ov = o.overrides;
    ov.insert(ov.end(), p.run_sets.begin(), p.run_sets.end());
    try {
      (void)load_scenario(o.scenario, ov);
      ++accepted;
    } catch (const ScenarioCombinationError& e) {
      p.refused = e.what();
      if (first_error.empty()) first_error = "sweep point " + p.name + ": " + e.what();
    }
  }
  if (accepted == 0) throw ScenarioError(first_error + " (and every other point is refused too)");
  for (const Point& p : plan.pts)
    if (!p.refused.empty()) std::cerr << "warning: sweep point " << p.name << " is refused: " << p.refused << "\n";
  plan.identity = input_identity(o.scenario, o.overrides);
  plan.identity["grid"] = o.grid;
  plan.identity["video"] = o.video;
  if (!o.from.empty()) plan.identity["from"] = fs::absolute(o.from).lexically_normal().string();
  if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out))) {
    std::ifstream f(out / "sweep.json");
    nlohmann::json old;
    try {
      old = nlohmann::json::parse(f);
    } catch (const std::exception&) {
      throw ScenarioError("--out " + out.string() + ": not empty and holds no sweep.json of a sweep; choose another folder");
    }
    if (old.value("identity", nlohmann::json()) != nlohmann::json(plan.identity))
      throw ScenarioError("--out " + out.string() +
                          ": holds another sweep (scenario, its text, --set, --grid or --video differ); "
                          "choose another folder");
  }
  return plan;
}

// sweep.json: the identity and each point's status, written atomically.
void write_sweep_state(const Plan& plan, const std::vector<std::string>& status) {
  nlohmann::ordered_json j;
  j["identity"] = plan.identity;
  j["points"] = nlohmann::json::array();
  for (std::size_t i = 0; i < plan.pts.size(); ++i)
    j["points"].push_back({{"name", plan.pts[i].name}, {"set", plan.pts[i].sets}, {"status", status[i]},
                           {"refused", plan.pts[i].refused}});
  const fs::path tmp = plan.out / "sweep.json.tmp";
  std::ofstream(tmp) << j.dump(2) << "\n";
  fs::rename(tmp, plan.out / "sweep.json");
}

// Runs every point not completed yet, `--jobs` at once, as `trayseg run`
// processes of self_exe (`trayseg resume` for a point with a checkpoint).
// False when a run cannot be started.
bool run_points(const SweepOptions& o, const Plan& plan, const std::string& self_exe) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const fs::path& out = plan.out;
  const std::vector<Point>& pts = plan.pts;
  fs::create_directories(out / "logs");
  std::vector<std::string> status(pts.size());
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    status[i] = pts[i].refused.empty() ? point_status(out / pts[i].name) : "refused";
    if (status[i] != "completed" && status[i] != "refused") todo.push_back(i);
  }
  write_sweep_state(plan, status);
  if (o.progress)
    std::fprintf(stderr, "sweep: %zu points, %zu to run, %zu already completed, %zu refused\n", pts.size(),
                 todo.size(), std::size_t(std::count(status.begin(), status.end(), "completed")),
                 std::size_t(std::count(status.begin(), status.end(), "refused")));
  const int jobs = std::max(1, resolve_threads(o.jobs));
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, finished = 0;
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && int(running.size()) < jobs) {
      const std::size_t i = todo[next++];
      const fs::path dir = out / pts[i].name;
      std::vector<std::string> args;
      if (fs::exists(dir / "checkpoint.bin")) {
        // A point stopped part-way (a signal, or its process killed after
        // a checkpoint.interval checkpoint) continues from its checkpoint,
        // with the bits of an uninterrupted run.
        args = {"resume", dir.string(), "--threads", "1", "--no-progress"};
      } else {
        args = {"run", o.scenario, "--out", dir.string(), "--threads", "1", "--no-progress", "--force"};
        for (const auto& ov : o.overrides) { args.push_back("--set"); args.push_back(ov); }
        for (const auto& ov : pts[i].run_sets) { args.push_back("--set"); args.push_back(ov); }
      }
      if (!o.video) args.push_back("--no-video");
      const pid_t pid = spawn_run(self_exe, args, out / "logs" / (pts[i].name + ".log"));
      if (pid < 0) {
        std::cerr << "error: cannot start " << self_exe << "\n";
        return false;
      }
      running[pid] = i;
      status[i] = "running";
    }
    write_sweep_state(plan, status);
    int ws = 0;
    const pid_t pid = waitpid(-1, &ws, 0);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t i = it->second;
    running.erase(it);
    status[i] = point_status(out / pts[i].name);
    ++finished;
    if (o.progress)
      std::fprintf(stderr, "sweep: %s (%s) %s, exit %d  [%zu/%zu, %.0f s]\n", pts[i].name.c_str(),
                   [&] { std::string t; for (const auto& x : pts[i].sets) t += (t.empty() ? "" : " ") + x; return t; }().c_str(),
                   status[i].c_str(), WIFEXITED(ws) ? WEXITSTATUS(ws) : -1, finished, todo.size(),
                   std::chrono::duration<double>(clock::now() - t0).count());
  }
  write_sweep_state(plan, status);
  return true;
}

void write_phase_diagram(const fs::path& file, const std::vector<Axis>& axes, const std::vector<Point>& pts,
                         const std::vector<Classified>& res) {
  std::ofstream csv(file);
  csv << "point";
  for (const auto& a : axes) csv << "," << a.key;
  csv << ",status,class,order,m_star,Sx_peak,Sy_peak,S_threshold,orientation,structure,sqrt3_peak,psi6_local,"
         "msd_over_Db2,t_end,wall_time,order_cg,stripe_count_rs,big_band_mean,stationary,stationary_since\n";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Classified& c = res[i];
    csv << pts[i].name;
    for (std::size_t k = 0; k < axes.size(); ++k) csv << "," << axes[k].values[pts[i].index[k]];
    char buf[256];
    std::snprintf(buf, sizeof buf, ",%s,%s,%.4g,%d,%.4g,%.4g,%.4g,%s,%s,%.4g,%.4g,%.4g,%.6g,%.4g",
                  c.status.c_str(), c.cls.c_str(), c.order, c.m_star, c.Sx, c.Sy, c.S_threshold,
                  c.orientation.c_str(), c.structure.c_str(), c.sqrt3, c.psi6, c.msd, c.t_end, c.wall);
    csv << buf;
    std::snprintf(buf, sizeof buf, ",%.4g,%d,%.4g,%d,%.6g\n", c.order_cg, c.stripe_count_rs, c.big_band_mean,
                  int(c.stationary), c.stationary_since);
    csv << buf;
  }
}

}  // namespace

int sweep_command(const SweepOptions& o, const std::string& self_exe) {
  Plan plan;
  try {
    plan = plan_sweep(o);
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
  const fs::path& out = plan.out;
  if (o.no_run) {
    // The table so far of a sweep that is running or was stopped: its
    // folder must hold the sweep (plan_sweep checked that it is this one).
    if (!fs::exists(out / "sweep.json")) {
      std::cerr << "error: --no-run: " << out.string() << " holds no sweep yet; run the sweep first\n";
      return kExitBadInput;
    }
  } else if (!run_points(o, plan, self_exe)) {
    return kExitFailure;
  }
  const std::vector<Axis>& axes = plan.axes;
  const std::vector<Point>& pts = plan.pts;
  std::vector<Classified> res(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    try {
      if (!pts[i].refused.empty()) res[i].status = "refused";
      else res[i] = classify(out / pts[i].name, o);
    } catch (const std::exception& e) {
      res[i].status = std::string("unreadable: ") + e.what();
    }
  }
  write_phase_diagram(out / "phase_diagram.csv", axes, pts, res);
  if (axes.size() <= 2) write_montage(out / "phase_diagram.png", axes, pts, res);
  const auto seed_axis = std::find_if(axes.begin(), axes.end(), [](const Axis& a) { return a.key == "run.seed"; });
  const bool ensemble = seed_axis != axes.end() && seed_axis->values.size() >= 2;
  if (ensemble) write_ensemble(out / "ensemble.csv", axes, pts, res, std::size_t(seed_axis - axes.begin()));
  std::size_t ok = 0, refused = 0;
  for (const auto& c : res) {
    ok += c.status == "completed";
    refused += c.status == "refused";
  }
  std::cerr << "wrote " << out.string() << "/{sweep.json,phase_diagram.csv" << (axes.size() <= 2 ? ",phase_diagram.png" : "")
            << (ensemble ? ",ensemble.csv" : "")
            << "}: " << ok << " of " << pts.size() << " points completed, " << refused << " refused\n";
  if (o.no_run) return kExitOk;  // the table was asked for, not the runs
  return ok + refused == pts.size() ? kExitOk : kExitFailure;
}

}  // namespace trayseg
