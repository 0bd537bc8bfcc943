#include "app/studies/compare.hpp"

#include "physics/analysis/analysis.hpp"
#include "physics/box2d/box2d_backend.hpp"
#include "physics/model/contact_law.hpp"
#include "app/setup/initial_state.hpp"
#include "physics/analysis/moments.hpp"
#include "physics/analysis/observables.hpp"
#include "app/driver/progress.hpp"
#include "render/renderer.hpp"
#include "app/driver/backend_factory.hpp"
#include "app/driver/run.hpp"
#include "app/driver/run_observers.hpp"
#include "app/driver/guard.hpp"
#include "app/driver/simulation.hpp"
#include "app/io/output_folder.hpp"
#include "app/io/summary.hpp"
#include "app/setup/initial_state.hpp"
#include "render/video.hpp"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

namespace trayseg {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// A JSON number, or null for NaN and infinities (JSON has no such numbers).
nlohmann::ordered_json num(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Shortest decimal text that reads back as exactly v (for --set values).
std::string exact_text(double v) {
  char buf[64];
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

// v rounded down to two significant digits (v > 0), as the double nearest that decimal.
double floor_two_digits(double v) {
  const int e = int(std::floor(std::log10(v))) - 1;
  double mant = std::floor(v / std::pow(10.0, e) + 1e-9);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0fe%d", mant, e);
  double r = std::strtod(buf, nullptr);
  if (r > v) {  // guard against the 1e-9 nudge
    std::snprintf(buf, sizeof buf, "%.0fe%d", mant - 1, e);
    r = std::strtod(buf, nullptr);
  }
  return r;
}

// One backend's Simulation on its own thread: run_until a target step,
// which the driver's guard checks there.
class Lane {
 public:
  Lane(std::unique_ptr<Backend> b, const SimulationOptions& so) : sim_(std::move(b), so) {
    thread_ = std::thread([this] { loop(); });
  }
  Lane(const Lane&) = delete;
  Lane& operator=(const Lane&) = delete;
  ~Lane() {
    {
      std::lock_guard<std::mutex> lk(mu_);
      quit_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  // The first frame (Simulation::start), on the calling thread, before any go().
  Outcome start() { return sim_.start(); }
  void go(std::uint64_t target) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      target_ = target;
      pending_ = true;
    }
    cv_.notify_all();
  }
  // The outcome of the last go(); rethrows an exception of the lane's thread.
  Outcome wait() {
    std::unique_lock<std::mutex> lk(mu_);
    cv_.wait(lk, [&] { return !pending_; });
    if (error_) {
      std::exception_ptr e = error_;
      error_ = nullptr;
      std::rethrow_exception(e);
    }
    return outcome_;
  }
  // Only while the lane is idle (after wait()).
  Simulation& sim() { return sim_; }
  const DiscState& state() const { return sim_.state(); }
  Backend& backend() { return sim_.backend(); }
  double seconds() const { return sim_.wall_seconds(); }

 private:
  void loop() {
    std::unique_lock<std::mutex> lk(mu_);
    for (;;) {
      cv_.wait(lk, [&] { return pending_ || quit_; });
      if (quit_) return;
      const std::uint64_t target = target_;
      lk.unlock();
      std::exception_ptr err;
      Outcome r;
      try {
        r = sim_.run_until(target);
      } catch (...) {
        err = std::current_exception();
      }
      lk.lock();
      outcome_ = r;
      error_ = err;
      pending_ = false;
      cv_.notify_all();
    }
  }

  Simulation sim_;
  std::thread thread_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::uint64_t target_ = 0;
  bool pending_ = false, quit_ = false;
  Outcome outcome_;
  std::exception_ptr error_;
};

// Observables of one backend at one sample.
struct Obs {
  double kT_big = 0, kT_small = 0, kT_ratio = kNaN, ke = 0;
  double order = kNaN;
  int m_star = 0;
  double Sx_peak = 0, Sy_peak = 0;
};

struct Sample {
  double t = 0;
  double dr_mean = 0, dr_max = 0;  // D_b
  Obs ref, b2d;
};

Obs observe(const DiscState& d, const Model& m, const SegregationOptions& seg) {
  Obs o;
  const auto k = species_kinetics(d, m);
  o.kT_big = k[0].kT;
  o.kT_small = k[1].kT;
  o.ke = k[0].kinetic_energy + k[1].kinetic_energy;
  o.kT_ratio = o.kT_small > 0 ? o.kT_big / o.kT_small : kNaN;
  o.order = segregation_order(d, m.Lx, m.Ly, seg).order;
  const StructureFactor f = big_structure_factor(d, m.Lx, m.Ly);
  o.m_star = f.m_star;
  o.Sx_peak = f.Sx_peak;
  o.Sy_peak = f.Sy_peak;
  return o;
}

// ---------------------------------------------------------------------------
// Drawing

const cv::Scalar kInkS(30, 30, 30);
const cv::Scalar kRefColour(178, 114, 0);   // Okabe-Ito blue
const cv::Scalar kB2dColour(0, 94, 213);    // vermillion
const cv::Scalar kMaxColour(233, 180, 86);  // sky blue
const cv::Scalar kMarkColour(115, 158, 0);  // bluish green
const cv::Scalar kGrey(150, 150, 150);
const cv::Scalar kGrid(228, 228, 228);

// Box2D's discs as rings over a frame of the same layout.
void draw_rings(cv::Mat& frame, const FrameLayout& L, const DiscState& s, const cv::Scalar& colour) {
  constexpr int kShift = 8;
  const double ppc = L.pixels_per_cm;
  const int thick = std::max(1, int(std::lround(ppc / 16)));
  for (std::size_t r = 0; r < L.rows.size(); ++r) {
    const TrayRow& row = L.rows[r];
    cv::Mat floor = frame(row.floor);
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double rad = 0.5 * s.diameter[i];
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const long k_lo = long(std::floor((row.x0 - rad - s.x[i]) / L.Lx));
      const long k_hi = long(std::ceil((row.x1 + rad - s.x[i]) / L.Lx));
      for (long k = k_lo; k <= k_hi; ++k) {
        const double cx = s.x[i] + double(k) * L.Lx;
        if (cx + rad <= row.x0 || cx - rad >= row.x1) continue;
        const cv::Point2d p = L.to_pixel(r, cx, s.y[i]) - cv::Point2d(row.floor.x, row.floor.y);
        const double rp = std::max(1.0, rad * ppc - 0.5 * thick);
        cv::circle(floor, cv::Point(int(std::lround(p.x * 256)), int(std::lround(p.y * 256))),
                   int(std::lround(rp * 256)), colour, thick, cv::LINE_AA, kShift);
      }
    }
  }
}

// A small line-plot kit on OpenCV: axes, ticks, grid, labels, legend.
struct Curve {
  std::vector<double> x, y;
  cv::Scalar colour;
  std::string label;
  bool dashed = false;
  int thickness = 2;
  bool markers = false;
};

void put_text(cv::Mat& img, const std::string& s, cv::Point org, double scale = 0.5,
              const cv::Scalar& c = kInkS, int thick = 1) {
  cv::putText(img, s, org, cv::FONT_HERSHEY_SIMPLEX, scale, c, thick, cv::LINE_AA);
}

cv::Size text_size(const std::string& s, double scale = 0.5, int thick = 1) {
  int base = 0;
  return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, thick, &base);
}

void put_text_vertical(cv::Mat& img, const std::string& s, cv::Point centre, double scale = 0.5) {
  const cv::Size sz = text_size(s, scale);
  cv::Mat t(sz.height + 8, sz.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  put_text(t, s, {2, sz.height + 3}, scale);
  cv::Mat r;
  cv::rotate(t, r, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect dst(centre.x - r.cols / 2, centre.y - r.rows / 2, r.cols, r.rows);
  dst &= cv::Rect(0, 0, img.cols, img.rows);
  if (dst.area() > 0) r(cv::Rect(0, 0, dst.width, dst.height)).copyTo(img(dst));
}

void dashed_line(cv::Mat& img, cv::Point2d a, cv::Point2d b, const cv::Scalar& c, int thick,
                 double on = 8, double off = 6) {
  const double len = cv::norm(b - a);
  if (len <= 0) return;
  const cv::Point2d u = (b - a) / len;
  for (double s = 0; s < len; s += on + off) {
    const double e = std::min(len, s + on);
    cv::line(img, a + u * s, a + u * e, c, thick, cv::LINE_AA);
  }
}

std::vector<double> nice_ticks(double lo, double hi, int target = 6) {
  const double span = hi - lo;
  const double raw = span / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = p;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= raw) { step = m * p; break; }
  std::vector<double> t;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
    t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

std::string tick_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

struct HLine { double y; cv::Scalar colour; std::string label; };
struct VLine { double x; cv::Scalar colour; std::string label; };

void draw_panel(cv::Mat& img, cv::Rect area, const std::string& title, const std::string& ylabel,
                const std::string& xlabel, double x0, double x1, const std::vector<Curve>& curves,
                bool logy, const std::vector<HLine>& hlines, const std::vector<VLine>& vlines,
                bool integer_y = false) {
  const int left = 90, right = 20, top = 34, bottom = xlabel.empty() ? 34 : 56;
  const cv::Rect box(area.x + left, area.y + top, area.width - left - right,
                     area.height - top - bottom);
  // y range from the finite (positive, for log) data and the lines.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto take = [&](double v) {
    if (!std::isfinite(v) || (logy && !(v > 0))) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  };
  for (const Curve& c : curves)
    for (double v : c.y) take(v);
  for (const HLine& h : hlines) take(h.y);
  if (!(lo <= hi)) { lo = logy ? 1e-3 : 0; hi = logy ? 1 : 1; }
  std::vector<double> ticks;
  if (logy) {
    double a = std::floor(std::log10(lo)), b = std::ceil(std::log10(hi));
    if (b <= a) b = a + 1;
    lo = std::pow(10.0, a);
    hi = std::pow(10.0, b);
    const int every = int(std::ceil((b - a) / 8));
    for (double e = a; e <= b; e += every) ticks.push_back(std::pow(10.0, e));
  } else {
    if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) { lo -= 0.5; hi += 0.5; }
    const double pad = 0.06 * (hi - lo);
    lo -= pad;
    hi += pad;
    ticks = nice_ticks(lo, hi);
    if (integer_y) {
      std::vector<double> it;
      for (double t : ticks)
        if (std::abs(t - std::round(t)) < 1e-9) it.push_back(std::round(t));
      if (it.size() >= 2) ticks = it;
    }
  }
  auto X = [&](double x) { return box.x + (x - x0) / (x1 - x0) * box.width; };
  auto Y = [&](double y) {
    const double f = logy ? (std::log10(y) - std::log10(lo)) / (std::log10(hi) - std::log10(lo))
                          : (y - lo) / (hi - lo);
    return box.y + box.height * (1 - f);
  };
  // Grid, ticks, labels.
  for (double t : ticks) {
    const double py = Y(t);
    if (py < box.y - 0.5 || py > box.y + box.height + 0.5) continue;
    cv::line(img, {box.x, int(std::lround(py))}, {box.x + box.width, int(std::lround(py))}, kGrid, 1);
    cv::line(img, {box.x - 5, int(std::lround(py))}, {box.x, int(std::lround(py))}, kInkS, 1);
    std::string s;
    if (logy) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "1e%d", int(std::lround(std::log10(t))));
      s = buf;
    } else {
      s = tick_label(t);
    }
    const cv::Size sz = text_size(s, 0.45);
    put_text(img, s, {box.x - 8 - sz.width, int(std::lround(py)) + sz.height / 2}, 0.45);
  }
  if (logy && std::log10(hi / lo) <= 6.5) {  // minor ticks 2..9 of each decade
    for (double d = lo; d < hi; d *= 10)
      for (int k = 2; k <= 9; ++k) {
        const double py = Y(d * k);
        cv::line(img, {box.x - 3, int(std::lround(py))}, {box.x, int(std::lround(py))}, kInkS, 1);
      }
  }
  for (double t : nice_ticks(x0, x1, 10)) {
    const double px = X(t);
    if (px < box.x - 0.5 || px > box.x + box.width + 0.5) continue;
    cv::line(img, {int(std::lround(px)), box.y}, {int(std::lround(px)), box.y + box.height}, kGrid, 1);
    cv::line(img, {int(std::lround(px)), box.y + box.height},
             {int(std::lround(px)), box.y + box.height + 5}, kInkS, 1);
    const std::string s = tick_label(t);
    const cv::Size sz = text_size(s, 0.45);
    put_text(img, s, {int(std::lround(px)) - sz.width / 2, box.y + box.height + 8 + sz.height}, 0.45);
  }
  // Reference lines.
  for (const HLine& h : hlines)
    dashed_line(img, {double(box.x), Y(h.y)}, {double(box.x + box.width), Y(h.y)}, h.colour, 1);
  for (const VLine& v : vlines) {
    if (!(v.x >= x0 && v.x <= x1)) continue;
    dashed_line(img, {X(v.x), double(box.y)}, {X(v.x), double(box.y + box.height)}, v.colour, 2);
    if (!v.label.empty()) put_text(img, v.label, {int(X(v.x)) + 6, box.y + 16}, 0.45, v.colour);
  }
  // Curves, clipped to the box, broken at values that cannot be drawn.
  cv::Mat plot = img(box);
  const cv::Point2d off(box.x, box.y);
  for (const Curve& c : curves) {
    std::vector<cv::Point> run;
    auto flush = [&] {
      if (run.size() >= 2 && !c.dashed) cv::polylines(plot, run, false, c.colour, c.thickness, cv::LINE_AA, 4);
      if (run.size() >= 2 && c.dashed)
        for (std::size_t k = 1; k < run.size(); ++k)
          if (k % 2) cv::line(plot, run[k - 1], run[k], c.colour, c.thickness, cv::LINE_AA, 4);
      run.clear();
    };
    for (std::size_t k = 0; k < c.x.size(); ++k) {
      const double v = c.y[k];
      if (!std::isfinite(v) || (logy && !(v > 0))) { flush(); continue; }
      const cv::Point2d p(X(c.x[k]) - off.x, Y(v) - off.y);
      run.emplace_back(int(std::lround(p.x * 16)), int(std::lround(p.y * 16)));
      if (c.markers) cv::circle(plot, run.back(), 3 * 16, c.colour, cv::FILLED, cv::LINE_AA, 4);
    }
    flush();
  }
  cv::rectangle(img, box, kInkS, 1);
  // Title, axis labels, legend.
  put_text(img, title, {box.x, area.y + 22}, 0.6, kInkS, 1);
  put_text_vertical(img, ylabel, {area.x + 18, box.y + box.height / 2}, 0.5);
  if (!xlabel.empty()) {
    const cv::Size sz = text_size(xlabel, 0.5);
    put_text(img, xlabel, {box.x + box.width / 2 - sz.width / 2, box.y + box.height + 44}, 0.5);
  }
  std::vector<std::pair<std::string, const Curve*>> entries;
  for (const Curve& c : curves)
    if (!c.label.empty()) entries.emplace_back(c.label, &c);
  std::vector<std::pair<std::string, cv::Scalar>> extra;
  for (const HLine& h : hlines)
    if (!h.label.empty()) extra.emplace_back(h.label, h.colour);
  const int n = int(entries.size() + extra.size());
  if (n) {
    int w = 0;
    for (const auto& e : entries) w = std::max(w, text_size(e.first, 0.45).width);
    for (const auto& e : extra) w = std::max(w, text_size(e.first, 0.45).width);
    const cv::Rect lg(box.x + box.width - w - 60, box.y + 8, w + 52, 20 * n + 8);
    cv::rectangle(img, lg, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(img, lg, kGrey, 1);
    int y = lg.y + 18;
    for (const auto& e : entries) {
      const cv::Point a(lg.x + 8, y - 5), b(lg.x + 36, y - 5);
      if (e.second->dashed) dashed_line(img, a, b, e.second->colour, e.second->thickness, 6, 4);
      else cv::line(img, a, b, e.second->colour, e.second->thickness, cv::LINE_AA);
      put_text(img, e.first, {lg.x + 44, y}, 0.45);
      y += 20;
    }
    for (const auto& e : extra) {
      dashed_line(img, {double(lg.x + 8), double(y - 5)}, {double(lg.x + 36), double(y - 5)}, e.second, 1, 5, 3);
      put_text(img, e.first, {lg.x + 44, y}, 0.45);
      y += 20;
    }
  }
}

cv::Mat plot_compare(const std::vector<Sample>& S, double duration, double threshold,
                     double t_decor, double kT_noise_ratio, const std::string& heading) {
  const int W = 1200, H = 1380, head = 44;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  put_text(img, heading, {20, 30}, 0.6, kInkS, 1);
  std::vector<double> t;
  for (const Sample& s : S) t.push_back(s.t);
  auto col = [&](auto f) {
    std::vector<double> v;
    for (const Sample& s : S) v.push_back(f(s));
    return v;
  };
  std::vector<VLine> vl;
  if (std::isfinite(t_decor)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "decorrelated %.3g s", t_decor);
    vl.push_back({t_decor, kMarkColour, buf});
  }
  const int ph = (H - head) / 4;
  char thr[64];
  std::snprintf(thr, sizeof thr, "threshold %g D_b", threshold);
  draw_panel(img, {0, head, W, ph}, "Position difference reference - Box2D, per disc (minimum image in x)",
             "|dr| / D_b", "", 0, duration,
             {{t, col([](const Sample& s) { return s.dr_mean; }), kInkS, "mean over discs"},
              {t, col([](const Sample& s) { return s.dr_max; }), kMaxColour, "max over discs"}},
             true, {{threshold, kGrey, thr}}, vl);
  std::vector<VLine> vl2 = vl;
  for (auto& v : vl2) v.label.clear();
  draw_panel(img, {0, head + ph, W, ph}, "Temperature ratio kT_big / kT_small", "kT_b / kT_s", "", 0,
             duration,
             {{t, col([](const Sample& s) { return s.ref.kT_ratio; }), kRefColour, "reference"},
              {t, col([](const Sample& s) { return s.b2d.kT_ratio; }), kB2dColour, "Box2D"}},
             false, {{kT_noise_ratio, kGrey, "noise only: mu_s / mu_b"}}, vl2);
  draw_panel(img, {0, head + 2 * ph, W, ph}, "Segregation order parameter (0 mixed, 1 segregated)",
             "order", "", 0, duration,
             {{t, col([](const Sample& s) { return s.ref.order; }), kRefColour, "reference"},
              {t, col([](const Sample& s) { return s.b2d.order; }), kB2dColour, "Box2D"}},
             false, {}, vl2);
  draw_panel(img, {0, head + 3 * ph, W, ph}, "Stripe-pair count m* (peak of S_x of the big discs)",
             "m*", "t (s)", 0, duration,
             {{t, col([](const Sample& s) { return double(s.ref.m_star); }), kRefColour, "reference", false, 2, true},
              {t, col([](const Sample& s) { return double(s.b2d.m_star); }), kB2dColour, "Box2D", true, 2, true}},
             false, {}, vl2, true);
  return img;
}

// ---------------------------------------------------------------------------

nlohmann::ordered_json stat_block(const std::vector<Sample>& S, std::size_t from,
                                  double (*get)(const Obs&)) {
  auto mean_sd = [&](bool b2d) {
    std::vector<double> v;
    for (std::size_t k = from; k < S.size(); ++k) {
      const double x = get(b2d ? S[k].b2d : S[k].ref);
      if (std::isfinite(x)) v.push_back(x);
    }
    const Moments m = moments(v);
    return std::pair<double, double>{m.mean, m.sd};
  };
  const auto [mr, sr] = mean_sd(false);
  const auto [mb, sb] = mean_sd(true);
  nlohmann::ordered_json j;
  j["reference"] = num(mr);
  j["box2d"] = num(mb);
  j["difference"] = num(mb - mr);
  j["relative_difference"] = num(mr != 0 ? (mb - mr) / std::abs(mr) : kNaN);
  j["reference_sd"] = num(sr);
  j["box2d_sd"] = num(sb);
  return j;
}

int mode_of(const std::vector<Sample>& S, std::size_t from, bool b2d) {
  std::map<int, int> c;
  for (std::size_t k = from; k < S.size(); ++k) ++c[b2d ? S[k].b2d.m_star : S[k].ref.m_star];
  int best = 0, n = -1;
  for (const auto& [m, k] : c)
    if (k > n) { best = m; n = k; }
  return best;
}

std::string csv_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

CompareTimeStep compare_time_step(const Scenario& s) {
  CompareTimeStep c;
  Scenario b = s;
  b.backend = "box2d";
  c.box2d_dt = b.backend_dt();
  const ContactLimits cl = contact_limits(s.model());
  c.reference_limit = cl.stability_limit;
  c.stiffest = cl.stiffest;
  c.cap = floor_two_digits(kCompareCapFactor * c.reference_limit);
  c.capped = c.box2d_dt > c.cap;
  c.dt = c.capped ? c.cap : c.box2d_dt;
  return c;
}

int compare_command(const CompareOptions& o) {
  // 1. Everything that can refuse the input happens before the folder exists.
  Scenario s, sr, sb;
  CompareTimeStep ts;
  DiscState init;
  std::unique_ptr<Lane> ref, b2d;
  std::vector<std::string> ref_warnings;
  const fs::path out = o.out.empty() ? fs::path("runs") / ("compare_" + fs::path(o.scenario).stem().string())
                                     : fs::path(o.out);
  const auto t_init = Clock::now();
  try {
    if (!(o.threshold > 0) || !std::isfinite(o.threshold))
      throw ScenarioError("--threshold " + exact_text(o.threshold) + ": must be a positive number (D_b)");
    if (!(o.overlay_speedup > 0) || !std::isfinite(o.overlay_speedup))
      throw ScenarioError("--overlay-speedup " + exact_text(o.overlay_speedup) + ": must be > 0");
    s = load_for_output(o.scenario, o.overrides, out, o.force);
    ts = compare_time_step(s);
    // Both backends from the same file and overrides, at the common step.
    auto with = [&](const std::string& backend) {
      std::vector<std::string> ov = o.overrides;
      ov.push_back("run.backend=" + backend);
      ov.push_back("run.dt=" + exact_text(ts.dt));
      ov.push_back("box2d.dt=" + exact_text(ts.dt));
      std::vector<std::string> w;
      Scenario x = load_scenario(o.scenario, ov, &w);
      if (backend == "reference") ref_warnings = w;
      return x;
    };
    sr = with("reference");
    sb = with("box2d");
    if (sr.backend_dt() != ts.dt || sb.backend_dt() != ts.dt)
      throw std::logic_error("compare: the two backends do not share the time step");
    for (const auto& w : ref_warnings)
      if (w.rfind("run.dt", 0) == 0) std::cerr << "warning: reference: " << w << "\n";
    if (ts.capped)
      std::cerr << "note: Box2D's step " << exact_text(ts.box2d_dt) << " s is above the reference's cap "
                << exact_text(ts.cap) << " s (" << kCompareCapFactor << " x the " << ts.stiffest
                << " stability limit " << exact_text(ts.reference_limit)
                << " s): both run at " << exact_text(ts.dt) << " s\n";
    init = build_initial_state(s);
    check_initial_state(sr, init, "reference");
    check_initial_state(sb, init, "box2d");
    // As `trayseg run`: the guard of the run (app/driver/guard.hpp) on both.
    SimulationOptions so;
    so.guard = guard_limits(s.init_max_overlap);
    for (const Scenario* x : {&sr, &sb}) {
      std::unique_ptr<Backend> b = make_backend(*x, init, 1);
      if (const auto t = check_overlap(init, b->model(), b->name(), b->take_diagnostics().max_overlap, so.guard))
        refuse_initial_state(*x, init, b->name(), *t);
      (x == &sr ? ref : b2d) = std::make_unique<Lane>(std::move(b), so);
    }
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {  // a backend refused the initial state
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
  const double init_seconds = seconds_since(t_init);

  int status = kExitOk;
  std::string failure;
  nlohmann::ordered_json failure_j;
  try {
    // 2. Outputs.
    fs::create_directories(out);
    std::ofstream(out / "scenario.toml") << sr.to_toml();
    std::ofstream csv(out / "compare.csv");
    csv << "t,dr_mean_Db,dr_max_Db";
    for (const char* b : {"reference", "box2d"})
      for (const char* q : {"kT_big", "kT_small", "kT_ratio", "order", "m_star", "Sx_peak", "Sy_peak"})
        csv << "," << q << "_" << b;
    csv << "\n";

    const Model& mr = ref->backend().model();
    const Model& mb = b2d->backend().model();
    const double dt = mr.dt, Lx = mr.Lx, Ly = mr.Ly;
    const double Db = s.big.diameter;
    const std::size_t n = init.size();
    const std::uint64_t total = std::uint64_t(std::llround(s.duration / dt));
    const std::uint64_t series_every = std::max<std::uint64_t>(1, std::llround(s.series_interval / dt));
    const std::uint64_t frame_every = std::max<std::uint64_t>(1, std::llround(s.video_frame_interval() / dt));
    const std::uint64_t overlay_every =
        std::max<std::uint64_t>(1, std::llround(o.overlay_speedup / s.video_fps / dt));
    SegregationOptions seg;
    seg.seed = s.seed;  // the same label shuffles for both backends

    // Video layout: side by side, or stacked when that would be wider than 1920 px.
    RenderOptions ropt = render_options(s);
    const FrameLayout L = frame_layout(Lx, Ly, ropt);
    const bool stacked = 2 * L.size.width > 1920;
    RenderOptions oopt = ropt;
    oopt.outline_px = 0;  // rims only on the Box2D rings
    VideoSink video, overlay;
    if (o.video) {
      try {
        const cv::Size both = stacked ? cv::Size(L.size.width, 2 * L.size.height)
                                      : cv::Size(2 * L.size.width, L.size.height);
        const std::string c1 = video.open((out / "compare.mp4").string(), s.video_fps, both);
        const std::string c2 = overlay.open((out / "compare_overlay.mp4").string(), s.video_fps, L.size);
        if (c1 != "avc1" || c2 != "avc1")
          std::cerr << "warning: H.264 (avc1) is not available; videos are written as " << c1 << "\n";
      } catch (const std::exception& e) {
        std::cerr << "warning: no video: " << e.what() << "\n";
        video.close();
        overlay.close();
      }
    }
    double render_seconds = 0, analysis_seconds = 0;
    bool overlay_on = overlay.is_open();
    auto frame_time = [&](std::uint64_t st) { return double(st) * dt; };
    auto render_pair = [&](std::uint64_t st) {
      const auto r0 = Clock::now();
      const double t = frame_time(st);
      RenderOptions a = ropt, b = ropt;
      a.overlay_text = settings_text("REFERENCE", mr, ref->state());
      b.overlay_text = settings_text("BOX2D", mb, b2d->state());
      const cv::Mat fa = render_frame(ref->state(), mr, t, a);
      const cv::Mat fb = render_frame(b2d->state(), mb, t, b);
      cv::Mat both;
      if (stacked) {
        cv::vconcat(fa, fb, both);
        cv::line(both, {0, fa.rows}, {both.cols - 1, fa.rows}, kInkS, 2);
      } else {
        cv::hconcat(fa, fb, both);
        cv::line(both, {fa.cols, 0}, {fa.cols, both.rows - 1}, kInkS, 2);
      }
      video.add(both);
      render_seconds += seconds_since(r0);
    };
    auto render_overlay = [&](std::uint64_t st, const PositionDifference& pd) {
      const auto r0 = Clock::now();
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "overlay: filled = reference, black rings = Box2D | mean |dr| %.3g D_b, max %.3g D_b",
                    pd.mean / Db, pd.max / Db);
      RenderOptions a = oopt;
      a.overlay_text = buf;
      cv::Mat f = render_frame(ref->state(), mr, frame_time(st), a);
      draw_rings(f, L, b2d->state(), kInkS);
      overlay.add(f);
      render_seconds += seconds_since(r0);
    };

    std::vector<Sample> samples;
    double t_decor = kNaN;
    const std::vector<double> milestones = {1e-3, 1e-2, 1e-1, 1.0};
    std::vector<double> milestone_t(milestones.size(), kNaN);
    auto take_sample = [&](std::uint64_t st) {
      const auto a0 = Clock::now();
      Sample x;
      x.t = double(st) * dt;
      const PositionDifference pd = position_difference(ref->state(), b2d->state(), Lx);
      x.dr_mean = pd.mean / Db;
      x.dr_max = pd.max / Db;
      x.ref = observe(ref->state(), mr, seg);
      x.b2d = observe(b2d->state(), mb, seg);
      csv << csv_number(x.t) << "," << csv_number(x.dr_mean) << "," << csv_number(x.dr_max);
      for (const Obs* ob : {&x.ref, &x.b2d})
        csv << "," << csv_number(ob->kT_big) << "," << csv_number(ob->kT_small) << ","
            << csv_number(ob->kT_ratio) << "," << csv_number(ob->order) << "," << ob->m_star << ","
            << csv_number(ob->Sx_peak) << "," << csv_number(ob->Sy_peak);
      csv << "\n";
      for (std::size_t k = 0; k < milestones.size(); ++k)
        if (std::isnan(milestone_t[k]) && x.dr_mean > milestones[k]) milestone_t[k] = x.t;
      if (std::isnan(t_decor) && x.dr_mean > o.threshold) t_decor = x.t;
      samples.push_back(x);
      analysis_seconds += seconds_since(a0);
      return x;
    };

    // Ends the comparison as a run ends: the first backend (in simulated
    // time) whose outcome is not ok gives the message and the exit code.
    auto failed = [&](Lane& lane, const Outcome& r) {
      if (r.ok()) return false;
      status = r.exit_code();
      failure = r.message;
      if (r.status == Outcome::Status::Stopped) {
        const GuardTrip& t = *r.trip;
        failure_j = {{"disc", t.disc}, {"dump_id", t.disc + 1}, {"step", r.step}, {"time", r.time},
                     {"backend", lane.backend().name()}, {"what", t.what}, {"likely_cause", t.cause}};
      } else {
        failure_j = {{"step", r.step}, {"time", r.time}, {"backend", lane.backend().name()}, {"what", r.message}};
      }
      return true;
    };
    auto either_failed = [&](const Outcome& a, const Outcome& b) {
      if (!a.ok() && (b.ok() || a.time <= b.time)) return failed(*ref, a);
      return failed(*b2d, b);
    };

    if (!either_failed(ref->start(), b2d->start())) take_sample(0);
    if (status == kExitOk && video.is_open()) render_pair(0);
    if (status == kExitOk && overlay_on) render_overlay(0, position_difference(ref->state(), b2d->state(), Lx));

    Progress progress(o.progress);
    const auto t0 = Clock::now();
    std::uint64_t step = 0;
    while (status == kExitOk && step < total) {
      auto next_multiple = [&](std::uint64_t every) { return (step / every + 1) * every; };
      std::uint64_t next = std::min(total, next_multiple(series_every));
      if (video.is_open()) next = std::min(next, next_multiple(frame_every));
      if (overlay_on) next = std::min(next, next_multiple(overlay_every));
      ref->go(next);
      b2d->go(next);
      const Outcome ra = ref->wait(), rb = b2d->wait();
      if (either_failed(ra, rb)) break;
      step = next;
      if (step % series_every == 0 || step == total) take_sample(step);
      if (video.is_open() && step % frame_every == 0) render_pair(step);
      if (overlay_on && step % overlay_every == 0) {
        render_overlay(step, position_difference(ref->state(), b2d->state(), Lx));
        if (std::isfinite(t_decor)) overlay_on = false;  // the early phase is over
      }
      progress.update(double(step) * dt, s.duration, seconds_since(t0), 2.0 * double(step) * double(n));
    }
    const double wall = seconds_since(t0);
    progress.finish(double(step) * dt, s.duration, wall, 2.0 * double(step) * double(n));
    csv.close();
    const std::size_t video_frames = video.frame_count(), overlay_frames = overlay.frame_count();
    const std::string codec = video.codec(), overlay_codec = overlay.codec();
    video.close();
    overlay.close();

    // Averages from the decorrelation time on (the second half without one).
    std::size_t from = 0;
    std::string window_rule;
    if (std::isfinite(t_decor)) {
      while (from < samples.size() && samples[from].t < t_decor) ++from;
      window_rule = "from the decorrelation time to the end";
    } else {
      while (from < samples.size() && samples[from].t < 0.5 * double(step) * dt) ++from;
      window_rule = "decorrelation not reached: the second half of the run";
    }
    const double kT_noise_ratio = s.small.drag / s.big.drag;
    {
      char head[256];
      std::snprintf(head, sizeof head, "trayseg compare %s: %zu big + %zu small discs, dt %g s, seed %llu",
                    fs::path(o.scenario).filename().string().c_str(),
                    std::size_t(std::count(init.species.begin(), init.species.end(), 0)),
                    std::size_t(std::count(init.species.begin(), init.species.end(), 1)), dt,
                    (unsigned long long)s.seed);
      const cv::Mat png = plot_compare(samples, double(step) * dt > 0 ? double(step) * dt : s.duration,
                                       o.threshold, t_decor, kT_noise_ratio, head);
      write_png((out / "compare.png").string(), png);
    }

    nlohmann::ordered_json j;
    j["scenario"] = s.source;
    j["overrides"] = o.overrides;
    j["status"] = status == kExitOk ? "completed" : "failed";
    if (!failure.empty()) {
      j["failure"] = failure;
      j["failure_details"] = failure_j;
    }
    j["discs"] = n;
    j["count_big"] = std::count(init.species.begin(), init.species.end(), 0);
    j["count_small"] = std::count(init.species.begin(), init.species.end(), 1);
    j["seed"] = s.seed;
    j["D_b"] = Db;
    j["duration"] = s.duration;
    j["simulated_time"] = double(step) * dt;
    j["steps"] = step;
    j["sample_interval"] = double(series_every) * dt;
    j["time_step"] = {
        {"dt", dt},
        {"box2d_dt", ts.box2d_dt},
        {"reference_stability_limit", ts.reference_limit},
        {"stiffest_contact", ts.stiffest},
        {"cap", ts.cap},
        {"cap_rule", "0.5 x the stability limit of the stiffest isolated contact, rounded down to two "
                     "significant digits (several contacts at once are stiffer than one; at the bare "
                     "limit the stripes state heats up without bound)"},
        {"capped", ts.capped},
        {"note", ts.capped ? "Box2D's step is above the reference's cap: both backends run at the cap, "
                             "the largest step both allow"
                           : "both backends run at Box2D's own step"},
        {"reference_warnings", ref_warnings},
    };
    nlohmann::ordered_json ms = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < milestones.size(); ++k) ms[exact_text(milestones[k])] = num(milestone_t[k]);
    j["decorrelation"] = {
        {"definition", "first sample time at which the mean over discs of |r_reference - r_box2d| "
                       "(minimum image in x) exceeds threshold_Db x D_b; resolution: one sample interval"},
        {"threshold_Db", o.threshold},
        {"reached", std::isfinite(t_decor)},
        {"time", num(t_decor)},
        {"first_time_above_Db", ms},
        {"dr_at_t0_Db", {{"mean", samples.front().dr_mean}, {"max", samples.front().dr_max}}},
        {"dr_at_t0_note", "both backends start from one state; Box2D keeps positions relative to the "
                          "tray centre (x - Lx/2) and adds Lx/2 back in read_state, which rounds a few "
                          "discs by up to one unit in the last place of Lx/2 (~1e-15 cm)"},
        {"dr_mean_Db_at_end", samples.back().dr_mean},
        {"dr_max_Db_at_end", samples.back().dr_max},
    };
    nlohmann::ordered_json st;
    st["window"] = {{"rule", window_rule},
                    {"from", from < samples.size() ? num(samples[from].t) : nlohmann::ordered_json()},
                    {"to", samples.back().t},
                    {"samples", samples.size() - std::min(from, samples.size())}};
    st["kT_big"] = stat_block(samples, from, [](const Obs& x) { return x.kT_big; });
    st["kT_small"] = stat_block(samples, from, [](const Obs& x) { return x.kT_small; });
    st["kT_ratio"] = stat_block(samples, from, [](const Obs& x) { return x.kT_ratio; });
    st["order"] = stat_block(samples, from, [](const Obs& x) { return x.order; });
    st["m_star"] = stat_block(samples, from, [](const Obs& x) { return double(x.m_star); });
    st["m_star_mode"] = {{"reference", mode_of(samples, from, false)}, {"box2d", mode_of(samples, from, true)}};
    st["Sx_peak"] = stat_block(samples, from, [](const Obs& x) { return x.Sx_peak; });
    st["Sy_peak"] = stat_block(samples, from, [](const Obs& x) { return x.Sy_peak; });
    st["noise_only_kT_ratio"] = kT_noise_ratio;
    st["note"] = "time averages over the samples of the window (finite values only); sd = spread of the "
                 "samples (they are correlated: not a standard error); difference = box2d - reference";
    j["statistics"] = st;

    const Box2DStats bs = box2d_stats(b2d->backend());
    const double steps_both = double(step) * double(n);
    nlohmann::ordered_json be;
    be["reference"] = {{"wall_time", ref->seconds()},
                       {"particle_steps_per_second", ref->seconds() > 0 ? steps_both / ref->seconds() : 0.0},
                       {"threads", 1},
                       {"skin", sr.skin},
                       {"model_dt", mr.dt}};
    be["box2d"] = {{"wall_time", b2d->seconds()},
                   {"particle_steps_per_second", b2d->seconds() > 0 ? steps_both / b2d->seconds() : 0.0},
                   {"threads", 1},
                   {"model_dt", mb.dt},
                   {"velocity_iterations", sb.box2d.velocity_iterations},
                   {"position_iterations", sb.box2d.position_iterations},
                   {"substeps", sb.box2d.substeps},
                   {"warm_starting", sb.box2d.warm_starting},
                   {"continuous", sb.box2d.continuous},
                   {"double_positions", sb.box2d.double_positions},
                   {"wraps", bs.wraps},
                   {"clamped", bs.clamped},
                   {"resyncs", bs.resyncs},
                   {"outside", bs.outside}};
    j["backends"] = be;
    j["wall_time"] = wall;
    j["init_wall_time"] = init_seconds;
    j["render_wall_time"] = render_seconds;
    j["analysis_wall_time"] = analysis_seconds;
    nlohmann::ordered_json files = {{"csv", "compare.csv"}, {"plot", "compare.png"}, {"scenario", "scenario.toml"}};
    if (!codec.empty())
      files["video"] = {{"file", "compare.mp4"}, {"codec", codec}, {"frames", video_frames},
                        {"fps", s.video_fps}, {"speedup", s.video_speedup},
                        {"layout", stacked ? "stacked: reference on top, Box2D below"
                                           : "side by side: reference left, Box2D right"}};
    if (!overlay_codec.empty())
      files["overlay_video"] = {{"file", "compare_overlay.mp4"}, {"codec", overlay_codec},
                                {"frames", overlay_frames}, {"fps", s.video_fps},
                                {"speedup", o.overlay_speedup},
                                {"content", "reference filled, Box2D as black rings; from t = 0 to "
                                            "the first frame after the decorrelation time"}};
    j["outputs"] = files;
    nlohmann::ordered_json v;
    for (const auto& [k, ver] : library_versions()) v[k] = ver;
    j["versions"] = v;
    std::ofstream(out / "compare.json") << j.dump(2) << "\n";

    if (!failure.empty()) std::cerr << "error: " << failure << "\n";
    std::cerr << "decorrelation (mean |dr| > " << o.threshold << " D_b): "
              << (std::isfinite(t_decor) ? exact_text(t_decor) + " s" : std::string("not reached")) << "\n";
    std::cerr << (status == kExitOk ? "wrote " : "partial outputs (status \"failed\" in compare.json): ")
              << out.string() << "/{compare.csv,compare.json,compare.png,scenario.toml"
              << (codec.empty() ? "" : ",compare.mp4") << (overlay_codec.empty() ? "" : ",compare_overlay.mp4")
              << "}\n";
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitFailure;
  }
  return status;
}

}  // namespace trayseg
