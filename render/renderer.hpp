// Offscreen frames of the tray with OpenCV: the tray floor between its two
// walls, a tick strip along each wall that moves with the tray displacement
// x_tray(t) = -A cos(w t), the discs (anti-aliased, sub-pixel), and an overlay
// band of three lines: the simulated time and x_tray(t), the legend; the drive
// (a double arrow along x and "drive: A = 1.2 cm, 12 Hz"), a scale bar; the
// caller's text. In the Fold and Window views each row carries its lab
// x-range above it ("x = 80 .. 160 cm"). A frame with the band is at least
// 660 px wide (so its lines fit), the rows centred in it. Text: Hershey
// simplex (cv::FONT_HERSHEY_SIMPLEX) at scale 0.45, 1 px, anti-aliased, in
// palette::kInk: capitals 10 px high.
//
// Coordinates: lab frame, cm. x is periodic with length Lx and runs to the
// right; y runs up, the wall y = 0 at the bottom of each tray row and y = Ly
// at its top. Colours are BGR (OpenCV order), frames CV_8UC3.
//
// Discs: cv::circle, filled, cv::LINE_AA, with 8 fractional bits of position
// and radius (shift = 8: 1/256 px). The radius asked of OpenCV is corrected
// for its anti-aliased fill, which comes out about 0.5 px too wide, so that a
// disc shows its true radius to 0.1 px at any scale; below 2.5 px of radius,
// where cv::circle fills a diamond, the same anti-aliased fill of a 12-gon
// (cv::ellipse2Poly + cv::fillConvexPoly) is used instead. A disc that crosses
// the periodic seam (or a fold or window edge) is drawn wherever it shows.
//
// The frame depends only on (discs, Lx, Ly, drive, t, options), not on the
// thread count: a state read back from a dump (%.17g round-trips every
// double) renders to the same bits as the state it was written from.
#pragma once

#include "physics/backend.hpp"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace trayseg {

// Colour-blind-safe palette (Okabe & Ito 2008, "Color Universal Design"), BGR.
namespace palette {
inline const cv::Vec3b kBig{178, 114, 0};          // blue #0072B2: species 0 (big)
inline const cv::Vec3b kSmall{0, 159, 230};        // orange #E69F00: species 1 (small)
inline const cv::Vec3b kOrigin{0, 94, 213};        // vermillion #D55E00: the tray's x = 0 tick
inline const cv::Vec3b kBackground{255, 255, 255}; // margins and overlay band
inline const cv::Vec3b kFloor{236, 236, 236};      // tray floor between the walls
inline const cv::Vec3b kWall{70, 70, 70};          // the walls y = 0 and y = Ly
inline const cv::Vec3b kRuler{205, 205, 205};      // tick strips along the walls
inline const cv::Vec3b kInk{30, 30, 30};           // ticks, text, scale bar, disc rims
}  // namespace palette

enum class ColorMode {
  Species,  // big = palette::kBig, small = palette::kSmall
  Speed,    // |v| through the viridis colormap (cv::COLORMAP_VIRIDIS: perceptually
            // uniform, colour-blind safe): 0 -> dark purple, speed_max and above -> yellow
};

enum class SpeedFrame {
  Lab,   // |v| with v the lab-frame velocity of DiscState
  Tray,  // |v - v_tray(t) x| : speed relative to the moving tray floor
};

enum class ViewMode {
  Full,    // the whole length [0, Lx) in one row
  Window,  // one row showing the lab x-range [window_x0, window_x0 + window_width)
  Fold,    // the whole length cut into fold_rows rows stacked top to bottom, row i
           // showing [i Lx / rows, (i + 1) Lx / rows)
};

struct RenderOptions {
  double pixels_per_cm = 20;   // scale (px/cm); lowered to fit max_frame_width
  int max_frame_width = 1920;  // widest frame (px); 0 = no limit. A wider layout lowers
                               // pixels_per_cm so that the frame fits
  ViewMode view = ViewMode::Full;
  double window_x0 = 0;        // Window: left edge of the range shown, lab frame (cm); any
                               // value, the periodic images fill it
  double window_width = 0;     // Window: width of the range (cm); 0 = Lx / 4 (paper Fig. 4)
  int fold_rows = 0;           // Fold: rows (1); 0 = the count in 1..16 giving the aspect
                               // ratio closest to 16:9
  ColorMode color = ColorMode::Species;
  SpeedFrame speed_frame = SpeedFrame::Lab;
  double speed_max = 20;       // Speed: the speed at the top of the colormap (cm/s)
  double outline_px = 1.0;     // dark rim of each disc (px), at most 1/5 of its radius;
                               // 0 = none
  bool ruler = true;           // tick strips along both walls, moving with x_tray(t)
  double tick_cm = 1;          // tick spacing in the tray frame (cm); every 5th is longer,
                               // the tray's own x = 0 (and its periodic images) is vermillion
  int threads = 0;             // discs are drawn in this many column bands in parallel
                               // (cv::parallel_for_); 0 = cv::getNumThreads(). The frame
                               // is the same for every value
  bool overlay = true;         // top band: time, x_tray, legend; drive, scale bar; overlay_text
  std::string overlay_text;    // the band's third line (backend name, settings), the
                               // caller's; ASCII (Hershey font); see settings_text()
};

// One tray row of a frame.
struct TrayRow {
  double x0 = 0, x1 = 0;  // lab x-range shown (cm), x1 > x0; may reach outside [0, Lx)
  cv::Rect floor;         // pixels of the tray floor: x0 at its left edge, x1 at its right,
                          // y = Ly at its top edge, y = 0 at its bottom edge
  std::string label;      // Fold, Window: its x-range, "x = 80 .. 160 cm" (cm, at most two
                          // decimals), drawn above the row's top ruler; "" in Full view
  cv::Point label_at;     // the left end of the label's baseline (px), at floor.x
  cv::Rect label_box;     // pixels the label's glyphs may cover (px)
};

// Where everything goes: depends on Lx, Ly and the options only.
struct FrameLayout {
  cv::Size size;               // frame size (px); width and height even (yuv420p)
  double pixels_per_cm = 0;    // scale actually used (px/cm)
  double Lx = 0, Ly = 0;       // tray (cm)
  int overlay_height = 0;      // height of the overlay band at the top (px)
  std::vector<TrayRow> rows;   // top to bottom
  cv::Rect drive_arrow;        // the band's double arrow along x, tip to tip (px): the drive
                               // direction; empty without the band
  cv::Point drive_text_at;     // left end of the baseline of "drive: A = 1.2 cm, 12 Hz" (px)

  // Sub-pixel position of the lab point (x, y) in row r, in OpenCV's convention
  // (pixel (i, j) is centred on (i, j), so a pixel's edges are at half-integers).
  // No periodic wrapping: x is taken as it is.
  cv::Point2d to_pixel(std::size_t r, double x, double y) const;
};

FrameLayout frame_layout(double Lx, double Ly, const RenderOptions& options);

// The frame at time t (s). Throws std::invalid_argument on bad options or a
// state whose arrays differ in length.
cv::Mat render_frame(const DiscState& discs, double Lx, double Ly, const TrayDrive& drive,
                     double t, const RenderOptions& options);
cv::Mat render_frame(const DiscState& discs, const Model& model, double t,
                     const RenderOptions& options);
// Same, drawing into `out` (reallocated only when its size or type differs).
void render_frame_into(cv::Mat& out, const DiscState& discs, double Lx, double Ly,
                       const TrayDrive& drive, double t, const RenderOptions& options);

// The overlay line used by render_run_folder, for callers that render live and
// want the same frames: "<backend> | tray 40 x 20 cm | A 1.2 cm, f 12 Hz |
// Gamma 0.2 | 306 big + 687 small".
std::string settings_text(const std::string& backend, double Lx, double Ly,
                          const TrayDrive& drive, double Gamma, const DiscState& discs);
std::string settings_text(const std::string& backend, const Model& model, const DiscState& discs);

// The colour a disc of this species and velocity gets at time t.
cv::Vec3b disc_color(int species, double vx, double vy, const TrayDrive& drive, double t,
                     const RenderOptions& options);

// PNG snapshot (cv::imwrite); throws std::runtime_error if it cannot be written.
void write_png(const std::string& path, const cv::Mat& frame);

}  // namespace trayseg
