#include "render/compare_frames.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace trayseg {

cv::Mat side_by_side(const cv::Mat& a, const cv::Mat& b, bool stacked) {
  cv::Mat both;
  if (stacked) {
    cv::vconcat(a, b, both);
    cv::line(both, {0, a.rows}, {both.cols - 1, a.rows}, kCompareInk, 2);
  } else {
    cv::hconcat(a, b, both);
    cv::line(both, {a.cols, 0}, {a.cols, both.rows - 1}, kCompareInk, 2);
  }
  return both;
}

void draw_rings(cv::Mat& frame, const FrameLayout& L, const DiscState& s, const cv::Scalar& colour) {
  constexpr int kShift = 8;  // sub-pixel bits of cv::circle's coordinates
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

}  // namespace trayseg
