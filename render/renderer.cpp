#include "render/renderer.hpp"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace trayseg {

namespace {

// Fixed pixel sizes of the furniture around the tray (px).
constexpr int kMarginX = 10;        // left and right of the tray rows
constexpr int kMarginBottom = 6;    // below the last row
constexpr int kMarginTop = 6;       // above the first row when there is no overlay band
constexpr int kOverlayHeight = 66;  // the band with three text lines
constexpr int kOverlayWidth = 660;  // narrowest frame with the band (px; max_frame_width may
                                    // lower it): its lines fit side by side
constexpr int kLabelHeight = 18;    // the x-range label above each row (Fold, Window)
constexpr int kRowGap = 10;         // between two rows (Fold)
constexpr int kArrowLength = 40;    // the drive's double arrow in the band, tip to tip (px)
constexpr int kArrowHead = 9;       // length of each arrowhead (px)
constexpr int kArrowHalf = 5;       // half the height of the arrowheads (px)
constexpr int kLine1 = 18, kLine2 = 38, kLine3 = 58;  // text baselines in the band (px)
constexpr int kMaxSide = 16384;     // refuse larger frames (px)

// Sub-pixel drawing: coordinates carry kShift fractional bits.
constexpr int kShift = 8;
constexpr double kOne = double(1 << kShift);

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.45;

int ruler_px(double ppc, const RenderOptions& o) {
  return o.ruler ? std::max(10, int(std::lround(0.6 * ppc))) : 0;
}
int wall_px(double ppc) { return std::max(2, int(std::lround(0.15 * ppc))); }
int cover(double cm, double ppc) { return std::max(1, int(std::ceil(cm * ppc - 1e-9))); }

cv::Scalar bgr(const cv::Vec3b& c) { return cv::Scalar(c[0], c[1], c[2]); }
cv::Point fixed_point(double x, double y) {
  return cv::Point(int(std::lround(x * kOne)), int(std::lround(y * kOne)));
}

void check_options(double Lx, double Ly, const RenderOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("render: " + what); };
  if (!(Lx > 0) || !(Ly > 0) || !std::isfinite(Lx) || !std::isfinite(Ly))
    bad("tray size Lx, Ly must be finite and > 0 (cm)");
  if (!(o.pixels_per_cm > 0) || !std::isfinite(o.pixels_per_cm))
    bad("pixels_per_cm must be finite and > 0");
  if (o.max_frame_width < 0 || (o.max_frame_width > 0 && o.max_frame_width < 2 * kMarginX + 8))
    bad("max_frame_width must be 0 (no limit) or at least " + std::to_string(2 * kMarginX + 8) +
        " px");
  if (!(o.window_width >= 0) || !std::isfinite(o.window_width) || !std::isfinite(o.window_x0))
    bad("window_x0 must be finite and window_width finite and >= 0 (cm)");
  if (o.threads < 0 || o.threads > 256) bad("threads must be 0 (OpenCV's count) .. 256");
  if (o.fold_rows < 0 || o.fold_rows > 64) bad("fold_rows must be 0 (auto) .. 64");
  if (!(o.speed_max > 0) || !std::isfinite(o.speed_max)) bad("speed_max must be > 0 (cm/s)");
  if (!(o.outline_px >= 0) || !std::isfinite(o.outline_px)) bad("outline_px must be >= 0");
  if (!(o.tick_cm > 0) || !std::isfinite(o.tick_cm)) bad("tick_cm must be > 0 (cm)");
}

void text(cv::Mat& img, const std::string& s, cv::Point at) {
  cv::putText(img, s, at, kFont, kFontScale, bgr(palette::kInk), 1, cv::LINE_AA);
}
int text_width(const std::string& s) {
  int base = 0;
  return cv::getTextSize(s, kFont, kFontScale, 1, &base).width;
}
// The box of text s drawn with its baseline's left end at `at`: from the top
// of its tallest glyph to the bottom of its descenders, and the pixel of
// anti-aliasing around that.
cv::Rect text_box(const std::string& s, cv::Point at) {
  int base = 0;
  const cv::Size z = cv::getTextSize(s, kFont, kFontScale, 1, &base);
  return {at.x - 1, at.y - z.height - 1, z.width + 2, z.height + base + 2};
}

// A length in cm as short text: at most two decimals, no trailing zeros.
std::string cm_text(double x) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.2f", x);
  std::string t = buf;
  while (!t.empty() && t.back() == '0') t.pop_back();
  if (!t.empty() && t.back() == '.') t.pop_back();
  return t == "-0" ? "0" : t;
}

FrameLayout layout_rows(double Lx, double Ly, const RenderOptions& o, int nrows) {
  FrameLayout L;
  L.Lx = Lx;
  L.Ly = Ly;
  const double width_cm = o.view == ViewMode::Full   ? Lx
                          : o.view == ViewMode::Fold ? Lx / nrows
                          : (o.window_width > 0 ? o.window_width : Lx / 4);
  double ppc = o.pixels_per_cm;
  if (o.max_frame_width > 0) {
    const int max_w = o.max_frame_width & ~1;
    const double fit = double(max_w - 2 * kMarginX) / width_cm;
    if (cover(width_cm, ppc) > max_w - 2 * kMarginX) ppc = fit;
  }
  L.pixels_per_cm = ppc;
  L.overlay_height = o.overlay ? kOverlayHeight : kMarginTop;
  const int fw = cover(width_cm, ppc), fh = cover(Ly, ppc);
  const int ruler = ruler_px(ppc, o), wall = wall_px(ppc);
  const int row_h = 2 * ruler + 2 * wall + fh;
  const int label_h = o.view == ViewMode::Full ? 0 : kLabelHeight;
  // With the band the frame is at least kOverlayWidth wide; the rows are centred.
  int w = 2 * kMarginX + fw;
  if (o.overlay)
    w = std::max(w, o.max_frame_width > 0 ? std::min(kOverlayWidth, o.max_frame_width & ~1)
                                          : kOverlayWidth);
  const int fx = kMarginX + (w - 2 * kMarginX - fw) / 2;
  int y = L.overlay_height;
  for (int r = 0; r < nrows; ++r) {
    TrayRow row;
    row.x0 = o.view == ViewMode::Window ? o.window_x0 : r * width_cm;
    row.x1 = row.x0 + width_cm;
    if (label_h > 0) {
      row.label = "x = " + cm_text(row.x0) + " .. " + cm_text(row.x1) + " cm";
      row.label_at = cv::Point(fx, y + kLabelHeight - 6);
      row.label_box = text_box(row.label, row.label_at);
    }
    y += label_h;
    row.floor = cv::Rect(fx, y + ruler + wall, fw, fh);
    L.rows.push_back(row);
    y += row_h + (r + 1 < nrows ? kRowGap : 0);
  }
  if (o.overlay) {
    L.drive_arrow = cv::Rect(kMarginX, kLine2 - 4 - kArrowHalf, kArrowLength, 2 * kArrowHalf);
    L.drive_text_at = cv::Point(kMarginX + kArrowLength + 8, kLine2);
  }
  const int h = y + kMarginBottom;
  L.size = cv::Size(w + (w & 1), h + (h & 1));
  return L;
}

// viridis, 256 entries, from OpenCV's own table.
const std::array<cv::Vec3b, 256>& viridis() {
  static const std::array<cv::Vec3b, 256> lut = [] {
    cv::Mat ramp(1, 256, CV_8UC1), col;
    for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = std::uint8_t(i);
    cv::applyColorMap(ramp, col, cv::COLORMAP_VIRIDIS);
    std::array<cv::Vec3b, 256> a{};
    for (int i = 0; i < 256; ++i) a[std::size_t(i)] = col.at<cv::Vec3b>(0, i);
    return a;
  }();
  return lut;
}

// Ticks of the tray frame along one strip; `down` = the ticks hang from the
// top edge of the strip (the bottom strip, below the wall y = 0).
void draw_ticks(cv::Mat& strip, const TrayRow& row, double ppc, double Lx, double x_tray,
                bool down, const RenderOptions& o) {
  const int h = strip.rows;
  const double tick = o.tick_cm;
  const long n_per_tray = std::max(1L, long(std::ceil(Lx / tick - 1e-9)));
  const bool minor = tick * ppc >= 4, major = 5 * tick * ppc >= 4;
  const double slack = 3 / ppc;
  const long m_lo = long(std::floor((row.x0 - x_tray) / Lx)) - 1;
  const long m_hi = long(std::ceil((row.x1 - x_tray) / Lx));
  for (long m = m_lo; m <= m_hi; ++m) {
    const double base = x_tray + double(m) * Lx;
    if (base + Lx < row.x0 - slack || base > row.x1 + slack) continue;
    const long j_lo = std::max(0L, long(std::floor((row.x0 - slack - base) / tick)));
    const long j_hi = std::min(n_per_tray - 1, long(std::ceil((row.x1 + slack - base) / tick)));
    for (long j = j_lo; j <= j_hi; ++j) {
      const bool origin = j == 0, big = j % 5 == 0;
      if (!origin && !(big ? major : minor)) continue;
      const double x = base + double(j) * tick;
      if (x < row.x0 - slack || x > row.x1 + slack) continue;
      const double px = (x - row.x0) * ppc - 0.5;
      const double len = origin ? h : big ? 0.7 * h : 0.4 * h;
      const double y0 = down ? -0.5 : h - 0.5, y1 = down ? len - 0.5 : h - 0.5 - len;
      cv::line(strip, fixed_point(px, y0), fixed_point(px, y1),
               bgr(origin ? palette::kOrigin : palette::kInk), origin ? 2 : 1, cv::LINE_AA,
               kShift);
    }
  }
}

// Vertices of the polygon that the fill of a disc of radius r (fixed point)
// uses: cv::circle's own choice (12, 20 or 72), and 12 below 2.5 px, where
// cv::circle would use 4 and we fill a 12-gon ourselves (see draw_discs).
int polygon_vertices(int r_fixed) {
  const int r = (r_fixed + (1 << (kShift - 1))) >> kShift;
  return r < 10 ? 12 : r < 15 ? 20 : 72;
}

// The radius to ask OpenCV for, in fixed point, so that the disc comes out
// with radius r_px: the anti-aliased fill adds a band of about 0.65 px around
// the polygon, and the inscribed n-gon has the area of a circle of radius
// r sqrt(n sin(2 pi / n) / (2 pi)). Measured: the anti-aliased area is then
// within 5% of pi r^2 from 1.5 px of radius up (test DiscAreaAtAnyScale);
// cv::circle with r_px itself is 0.5 px too wide (15% too much area at 7 px).
int drawn_radius(double r_px) {
  constexpr double kEdge = 0.65;  // px
  auto factor = [](int n) {
    const double a = 2 * kPi / n;
    return std::sqrt(n * std::sin(a) / (2 * kPi));
  };
  // Radius that comes out of asking for r_fixed.
  auto result = [&](int r_fixed) {
    return factor(polygon_vertices(r_fixed)) * r_fixed / kOne + kEdge;
  };
  // Each polygon's exact answer, and the two sides of each jump in vertex count
  // (where neither exact answer may be self-consistent): take the closest.
  const int half = 1 << (kShift - 1);
  const int candidates[] = {
      int(std::lround(std::max(0.25, (r_px - kEdge) / factor(12)) * kOne)),
      int(std::lround(std::max(0.25, (r_px - kEdge) / factor(20)) * kOne)),
      int(std::lround(std::max(0.25, (r_px - kEdge) / factor(72)) * kOne)),
      10 * (1 << kShift) - half - 1, 10 * (1 << kShift) - half,
      15 * (1 << kShift) - half - 1, 15 * (1 << kShift) - half};
  int best = candidates[0];
  for (int c : candidates)
    if (std::abs(result(c) - r_px) < std::abs(result(best) - r_px)) best = c;
  return best;
}

// Discs of one row, in disc order, onto the uniform floor. With bands > 1 the
// floor is cut into column bands drawn in parallel; each pixel still sees the
// same discs, unclipped, in the same order, shifted by whole pixels, so the
// frame does not depend on the band count (the tests check it).
void draw_discs(cv::Mat& floor, const TrayRow& row, double ppc, double Lx, double Ly,
                const DiscState& s, const std::vector<cv::Scalar>& fills, double outline_px,
                int bands) {
  struct Stamp {
    cv::Point c;     // centre, floor pixels << kShift
    int r_out, r_in; // radii << kShift; r_in < 0: no rim
    int left, right; // columns the disc (with anti-aliasing) can touch
    std::size_t i;
  };
  std::vector<Stamp> stamps;
  stamps.reserve(s.size() + 16);
  const double slack = 2 / ppc;  // anti-aliasing reaches about a pixel past the edge
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double r = 0.5 * s.diameter[i], x = s.x[i];
    if (!(r > 0) || !std::isfinite(x) || !std::isfinite(s.y[i]) || !std::isfinite(r)) continue;
    const double rp = r * ppc;
    const double py = (Ly - s.y[i]) * ppc - 0.5;
    const long k_lo = long(std::floor((row.x0 - r - slack - x) / Lx));
    const long k_hi = long(std::ceil((row.x1 + r + slack - x) / Lx));
    for (long k = k_lo; k <= k_hi; ++k) {
      const double cx = x + double(k) * Lx;
      if (cx + r + slack <= row.x0 || cx - r - slack >= row.x1) continue;
      const double px = (cx - row.x0) * ppc - 0.5;
      Stamp st;
      st.c = fixed_point(px, py);
      const double rim = std::min(outline_px, rp / 5);  // a thin rim on tiny discs
      st.r_out = drawn_radius(rp);
      st.r_in = rim > 0 ? drawn_radius(rp - rim) : -1;
      st.left = int(std::floor(px - rp - 2));
      st.right = int(std::ceil(px + rp + 2));
      st.i = i;
      stamps.push_back(st);
    }
  }
  const cv::Scalar rim = bgr(palette::kInk);
  auto draw = [&](cv::Mat& dst, int origin, int c0, int c1) {
    std::vector<cv::Point2d> poly_d;
    std::vector<cv::Point> poly;
    // cv::circle, except below 2.5 px of radius, where cv::circle fills a 4-gon
    // (a diamond): there the same anti-aliased fill of the 12-gon that cv::circle
    // uses from 2.5 to 9.5 px.
    auto disc = [&](cv::Mat& img, cv::Point c, int r, const cv::Scalar& colour) {
      if (r >= 3 * (1 << kShift) - (1 << (kShift - 1))) {
        cv::circle(img, c, r, colour, cv::FILLED, cv::LINE_AA, kShift);
        return;
      }
      cv::ellipse2Poly(cv::Point2d(c.x, c.y), cv::Size2d(r, r), 0, 0, 360, 30, poly_d);
      poly.resize(poly_d.size());
      for (std::size_t k = 0; k < poly_d.size(); ++k)
        poly[k] = cv::Point(int(std::lround(poly_d[k].x)), int(std::lround(poly_d[k].y)));
      cv::fillConvexPoly(img, poly, colour, cv::LINE_AA, kShift);
    };
    const cv::Point shift(origin << kShift, 0);
    for (const Stamp& st : stamps) {
      if (st.right < c0 || st.left >= c1) continue;
      const cv::Point c = st.c - shift;
      if (st.r_in >= 0) {
        disc(dst, c, st.r_out, rim);
        disc(dst, c, st.r_in, fills[st.i]);
      } else {
        disc(dst, c, st.r_out, fills[st.i]);
      }
    }
  };
  const int W = floor.cols;
  bands = std::max(1, std::min(bands, W / 32));
  if (bands == 1) {
    draw(floor, 0, 0, W);
    return;
  }
  // A band draws the discs that reach its columns into a scratch copy padded by
  // the widest disc, so that none of them is clipped except at the floor's own
  // edges, as in a single pass; then it keeps its own columns.
  int pad = 2;
  for (const Stamp& st : stamps) pad = std::max(pad, st.right - st.left + 2);
  const cv::Scalar floor_colour = bgr(palette::kFloor);
  cv::parallel_for_(cv::Range(0, bands), [&](const cv::Range& range) {
    for (int b = range.start; b < range.end; ++b) {
      const int c0 = int(std::int64_t(W) * b / bands), c1 = int(std::int64_t(W) * (b + 1) / bands);
      const int p0 = std::max(0, c0 - pad), p1 = std::min(W, c1 + pad);
      cv::Mat scratch(floor.rows, p1 - p0, CV_8UC3, floor_colour);
      draw(scratch, p0, c0, c1);
      scratch.colRange(c0 - p0, c1 - p0).copyTo(floor.colRange(c0, c1));
    }
  });
}

double nice_length(double max_cm) {
  static const double v[] = {0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000};
  double best = v[0];
  for (double x : v)
    if (x <= max_cm) best = x;
  return best;
}


// Line 2, left: the drive, a double arrow along x (the direction the tray
// moves) and "drive: A = 1.2 cm, 12 Hz"; "drive: none" without one.
void draw_drive(cv::Mat& img, const FrameLayout& L, const TrayDrive& drive) {
  char buf[96];
  const bool driven = drive.amplitude != 0 && drive.frequency != 0;
  if (!driven) {
    text(img, "drive: none", L.drive_text_at);
    return;
  }
  const cv::Rect a = L.drive_arrow;
  const double mid = a.y + kArrowHalf - 0.5, left = a.x - 0.5, right = a.x + a.width - 0.5;
  const cv::Scalar ink = bgr(palette::kInk);
  img(cv::Rect(a.x + kArrowHead - 1, a.y + kArrowHalf - 1, a.width - 2 * kArrowHead + 2, 2))
      .setTo(ink);
  for (double sgn : {1.0, -1.0}) {
    const double tip = sgn > 0 ? left : right, base = tip + sgn * kArrowHead;
    const cv::Point head[] = {fixed_point(tip, mid), fixed_point(base, mid - kArrowHalf),
                              fixed_point(base, mid + kArrowHalf)};
    cv::fillConvexPoly(img, head, 3, ink, cv::LINE_AA, kShift);
  }
  std::snprintf(buf, sizeof buf, "drive: A = %g cm, %g Hz", std::abs(drive.amplitude),
                drive.frequency);
  text(img, buf, L.drive_text_at);
}

// Line 1, right: the species legend or the speed colour bar.
void draw_legend(cv::Mat& img, const RenderOptions& o) {
  const int y1 = kLine1, right = img.cols - kMarginX;
  if (o.color == ColorMode::Species) {
    const std::string a = "big", b = "small";
    int x = right - text_width(b);
    text(img, b, {x, y1});
    x -= 10;
    cv::circle(img, fixed_point(x - 0.5, y1 - 4.5), int(5.5 * kOne), bgr(palette::kSmall),
               cv::FILLED, cv::LINE_AA, kShift);
    x -= 20 + text_width(a);
    text(img, a, {x, y1});
    x -= 10;
    cv::circle(img, fixed_point(x - 0.5, y1 - 4.5), int(7.5 * kOne), bgr(palette::kBig),
               cv::FILLED, cv::LINE_AA, kShift);
    return;
  }
  const int bar_w = 120, bar_h = 10;
  const cv::Rect bar(right - bar_w, y1 - bar_h, bar_w, bar_h);
  const auto& lut = viridis();
  for (int i = 0; i < bar_w; ++i) {
    const cv::Vec3b c = lut[std::size_t(i * 255 / (bar_w - 1))];
    img(cv::Rect(bar.x + i, bar.y, 1, bar.height)).setTo(bgr(c));
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, "|v|%s 0 .. %g cm/s",
                o.speed_frame == SpeedFrame::Tray ? " rel. tray" : "", o.speed_max);
  text(img, buf, {bar.x - 8 - text_width(buf), y1});
}

// The band: line 1 time and x_tray, legend; line 2 the drive, scale bar;
// line 3 the caller's text.
void draw_overlay(cv::Mat& img, const FrameLayout& L, const TrayDrive& drive, double t,
                  const RenderOptions& o) {
  const int right = img.cols - kMarginX;
  char buf[160];
  std::snprintf(buf, sizeof buf, "t = %.3f s    x_tray = %+.3f cm", t, drive.position(t));
  text(img, buf, {kMarginX, kLine1});
  draw_legend(img, o);
  draw_drive(img, L, drive);
  if (!o.overlay_text.empty()) text(img, o.overlay_text, {kMarginX, kLine3});

  // Scale bar, right-aligned on the second line.
  const double len_cm = nice_length(std::max(30.0, 0.16 * img.cols) / L.pixels_per_cm);
  const double len_px = len_cm * L.pixels_per_cm;
  const double bx1 = right - 0.5, bx0 = bx1 - len_px, by = kLine2 - 4;
  cv::rectangle(img, fixed_point(bx0, by - 1.5), fixed_point(bx1, by + 1.5), bgr(palette::kInk),
                cv::FILLED, cv::LINE_AA, kShift);
  for (double bx : {bx0, bx1})
    cv::line(img, fixed_point(bx, by - 5), fixed_point(bx, by + 5), bgr(palette::kInk), 1,
             cv::LINE_AA, kShift);
  std::snprintf(buf, sizeof buf, "%g cm", len_cm);
  text(img, buf, {int(bx0) - 8 - text_width(buf), kLine2});
}

// The x-range above each row (Fold, Window).
void draw_row_labels(cv::Mat& img, const FrameLayout& L) {
  for (const TrayRow& row : L.rows)
    if (!row.label.empty())
      text(img, row.label, row.label_at);
}

}  // namespace

cv::Point2d FrameLayout::to_pixel(std::size_t r, double x, double y) const {
  const TrayRow& row = rows.at(r);
  return {row.floor.x + (x - row.x0) * pixels_per_cm - 0.5,
          row.floor.y + (Ly - y) * pixels_per_cm - 0.5};
}

FrameLayout frame_layout(double Lx, double Ly, const RenderOptions& o) {
  check_options(Lx, Ly, o);
  FrameLayout L;
  if (o.view != ViewMode::Fold) {
    L = layout_rows(Lx, Ly, o, 1);
  } else if (o.fold_rows > 0) {
    L = layout_rows(Lx, Ly, o, o.fold_rows);
  } else {
    double best = 1e300;
    for (int n = 1; n <= 16; ++n) {
      FrameLayout c = layout_rows(Lx, Ly, o, n);
      const double miss = std::abs(std::log(double(c.size.width) / c.size.height / (16.0 / 9.0)));
      if (miss < best) {
        best = miss;
        L = std::move(c);
      }
    }
  }
  if (L.size.width > kMaxSide || L.size.height > kMaxSide)
    throw std::invalid_argument("render: the frame would be " + std::to_string(L.size.width) +
                                " x " + std::to_string(L.size.height) +
                                " px; lower pixels_per_cm or set max_frame_width (at most " +
                                std::to_string(kMaxSide) + " px a side)");
  return L;
}

cv::Vec3b disc_color(int species, double vx, double vy, const TrayDrive& drive, double t,
                     const RenderOptions& o) {
  if (o.color == ColorMode::Species) return species == 0 ? palette::kBig : palette::kSmall;
  const double ux = o.speed_frame == SpeedFrame::Tray ? vx - drive.velocity(t) : vx;
  const double v = std::hypot(ux, vy) / o.speed_max;
  const int idx = v >= 1 ? 255 : v > 0 ? int(std::lround(v * 255)) : 0;  // NaN -> 0
  return viridis()[std::size_t(idx)];
}

void render_frame_into(cv::Mat& out, const DiscState& s, double Lx, double Ly,
                       const TrayDrive& drive, double t, const RenderOptions& o) {
  const std::size_t n = s.size();
  if (s.y.size() != n || s.vx.size() != n || s.vy.size() != n || s.diameter.size() != n ||
      s.species.size() != n)
    throw std::invalid_argument("render: DiscState arrays differ in length");
  const FrameLayout L = frame_layout(Lx, Ly, o);
  const double ppc = L.pixels_per_cm;
  out.create(L.size, CV_8UC3);
  out.setTo(bgr(palette::kBackground));
  const double x_tray = drive.position(t);
  const int ruler = ruler_px(ppc, o), wall = wall_px(ppc);
  std::vector<cv::Scalar> fills(n);
  for (std::size_t i = 0; i < n; ++i)
    fills[i] = bgr(disc_color(s.species[i], s.vx[i], s.vy[i], drive, t, o));
  const int bands = o.threads > 0 ? o.threads : std::max(1, cv::getNumThreads());
  for (const TrayRow& row : L.rows) {
    const cv::Rect& f = row.floor;
    out(cv::Rect(f.x, f.y - wall, f.width, wall)).setTo(bgr(palette::kWall));
    out(cv::Rect(f.x, f.y + f.height, f.width, wall)).setTo(bgr(palette::kWall));
    out(f).setTo(bgr(palette::kFloor));
    if (ruler > 0) {
      cv::Mat top = out(cv::Rect(f.x, f.y - wall - ruler, f.width, ruler));
      cv::Mat bottom = out(cv::Rect(f.x, f.y + f.height + wall, f.width, ruler));
      top.setTo(bgr(palette::kRuler));
      bottom.setTo(bgr(palette::kRuler));
      draw_ticks(top, row, ppc, Lx, x_tray, false, o);
      draw_ticks(bottom, row, ppc, Lx, x_tray, true, o);
    }
    cv::Mat floor = out(f);
    draw_discs(floor, row, ppc, Lx, Ly, s, fills, o.outline_px, bands);
  }
  draw_row_labels(out, L);
  if (o.overlay) draw_overlay(out, L, drive, t, o);
}

cv::Mat render_frame(const DiscState& s, double Lx, double Ly, const TrayDrive& drive, double t,
                     const RenderOptions& o) {
  cv::Mat out;
  render_frame_into(out, s, Lx, Ly, drive, t, o);
  return out;
}

cv::Mat render_frame(const DiscState& s, const Model& m, double t, const RenderOptions& o) {
  return render_frame(s, m.Lx, m.Ly, m.drive, t, o);
}

std::string settings_text(const std::string& backend, double Lx, double Ly,
                          const TrayDrive& drive, double Gamma, const DiscState& s) {
  const std::size_t big = std::size_t(std::count(s.species.begin(), s.species.end(), 0));
  char buf[320];
  std::snprintf(buf, sizeof buf, "%s | tray %g x %g cm | A %g cm, f %g Hz | Gamma %g | %zu big + %zu small",
                backend.c_str(), Lx, Ly, drive.amplitude, drive.frequency, Gamma, big,
                s.size() - big);
  return buf;
}

std::string settings_text(const std::string& backend, const Model& m, const DiscState& s) {
  return settings_text(backend, m.Lx, m.Ly, m.drive, m.Gamma, s);
}

void write_png(const std::string& path, const cv::Mat& frame) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, frame);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw std::runtime_error(path + ": cannot write PNG");
}

}  // namespace trayseg
