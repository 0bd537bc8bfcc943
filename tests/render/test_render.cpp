// Rendering (issue 4): frames show each species in its colour where the discs
// are and the floor elsewhere, discs across the periodic seam on both sides,
// the ruler moving with x_tray(t); a frame rendered from a dump equals the
// frame rendered from the live state. (Videos: test_video.cpp.)
#include "app/io/dump.hpp"
#include "tests/helpers.hpp"
#include "tests/render/render_support.hpp"
#include "app/setup/initial_state.hpp"
#include "render/renderer.hpp"
#include "app/io/scenario.hpp"

#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <unistd.h>

namespace trayseg::test {
namespace {

namespace fs = std::filesystem;

cv::Point px_of(const FrameLayout& L, std::size_t row, double x, double y) {
  const cv::Point2d p = L.to_pixel(row, x, y);
  return {int(std::lround(p.x)), int(std::lround(p.y))};
}

// Every pixel of row r whose centre lies within radius (cm) of (x, y).
template <class F>
void for_pixels_within(const FrameLayout& L, std::size_t r, double x, double y, double radius,
                       F f) {
  const double ppc = L.pixels_per_cm;
  const cv::Point2d c = L.to_pixel(r, x, y);
  const double rp = radius * ppc;
  for (int j = int(std::floor(c.y - rp)); j <= int(std::ceil(c.y + rp)); ++j)
    for (int i = int(std::floor(c.x - rp)); i <= int(std::ceil(c.x + rp)); ++i)
      if (std::hypot(i - c.x, j - c.y) <= rp) f(cv::Point(i, j));
}

TEST(RenderFrame, SpeciesColourAtDiscsAndFloorElsewhere) {
  DiscState s;
  add_disc(s, 0, 1.0, 10.0, 5.0, 0, 0);
  add_disc(s, 1, 0.7, 25.3, 12.6, 0, 0);
  add_disc(s, 0, 1.1, 33.37, 17.91, 0, 0);
  const RenderOptions o;
  const FrameLayout L = frame_layout(40, 20, o);
  const cv::Mat img = render_frame(s, 40, 20, kDrive, 0.0131, o);
  ASSERT_EQ(img.size(), L.size);
  ASSERT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(img.cols % 2, 0);
  EXPECT_EQ(img.rows % 2, 0);
  ASSERT_EQ(L.rows.size(), 1u);
  EXPECT_EQ(L.pixels_per_cm, 20);

  // Inside each disc, one rim width plus a pixel away from its edge: exactly its colour.
  const double inset = (o.outline_px + 1.0) / L.pixels_per_cm;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const cv::Vec3b want = s.species[i] == 0 ? palette::kBig : palette::kSmall;
    EXPECT_EQ(img.at<cv::Vec3b>(px_of(L, 0, s.x[i], s.y[i])), want) << "centre of disc " << i;
    int inside = 0, wrong = 0;
    for_pixels_within(L, 0, s.x[i], s.y[i], 0.5 * s.diameter[i] - inset, [&](cv::Point p) {
      ++inside;
      wrong += img.at<cv::Vec3b>(p) != want;
    });
    EXPECT_GT(inside, 50) << i;
    EXPECT_EQ(wrong, 0) << "disc " << i << ": " << wrong << " of " << inside << " pixels";
  }
  // Every floor pixel two pixels or more outside every disc is the floor colour.
  const cv::Rect f = L.rows[0].floor;
  EXPECT_EQ(f.width, 800);
  EXPECT_EQ(f.height, 400);
  int floor_px = 0, wrong = 0;
  for (int j = f.y; j < f.y + f.height; ++j)
    for (int i = f.x; i < f.x + f.width; ++i) {
      bool near = false;
      for (std::size_t k = 0; k < s.size(); ++k) {
        const cv::Point2d c = L.to_pixel(0, s.x[k], s.y[k]);
        near |= std::hypot(i - c.x, j - c.y) < 0.5 * s.diameter[k] * L.pixels_per_cm + 2;
      }
      if (near) continue;
      ++floor_px;
      wrong += img.at<cv::Vec3b>(j, i) != palette::kFloor;
    }
  EXPECT_GT(floor_px, 300000);
  EXPECT_EQ(wrong, 0);
  // The walls just outside y = 0 and y = Ly, and the white margin.
  EXPECT_EQ(img.at<cv::Vec3b>(f.y - 1, f.x + 5), palette::kWall);
  EXPECT_EQ(img.at<cv::Vec3b>(f.y + f.height, f.x + 5), palette::kWall);
  EXPECT_EQ(img.at<cv::Vec3b>(f.y + 200, 2), palette::kBackground);
  EXPECT_EQ(img.at<cv::Vec3b>(img.rows - 1, img.cols - 1), palette::kBackground);
}

TEST(RenderFrame, SeamCrossingDiscAppearsAtBothEdges) {
  const double Lx = 40, Ly = 20;
  DiscState s;
  add_disc(s, 0, 1.0, 0.2, 6.0, 0, 0);    // crosses x = 0: its image reaches Lx - 0.3
  add_disc(s, 1, 0.7, 39.85, 14.0, 0, 0); // crosses x = Lx: reaches 0.2
  const RenderOptions o;
  const FrameLayout L = frame_layout(Lx, Ly, o);
  const cv::Mat img = render_frame(s, Lx, Ly, kDrive, 0, o);
  EXPECT_EQ(img.at<cv::Vec3b>(px_of(L, 0, 0.1, 6.0)), palette::kBig);
  EXPECT_EQ(img.at<cv::Vec3b>(px_of(L, 0, Lx - 0.15, 6.0)), palette::kBig);
  EXPECT_EQ(img.at<cv::Vec3b>(px_of(L, 0, Lx - 0.6, 6.0)), palette::kFloor);
  EXPECT_EQ(img.at<cv::Vec3b>(px_of(L, 0, Lx - 0.1, 14.0)), palette::kSmall);
  EXPECT_EQ(img.at<cv::Vec3b>(px_of(L, 0, 0.05, 14.0)), palette::kSmall);
  EXPECT_EQ(img.at<cv::Vec3b>(px_of(L, 0, 0.4, 14.0)), palette::kFloor);
  // The first and last floor columns both carry the big disc's colour at its height.
  const cv::Rect f = L.rows[0].floor;
  const int j = px_of(L, 0, 0, 6.0).y;
  EXPECT_EQ(img.at<cv::Vec3b>(j, f.x), palette::kBig);
  EXPECT_EQ(img.at<cv::Vec3b>(j, f.x + f.width - 1), palette::kBig);
  // Nothing of them spills into the margins.
  EXPECT_EQ(img.at<cv::Vec3b>(j, f.x - 1), palette::kBackground);
  EXPECT_EQ(img.at<cv::Vec3b>(j, f.x + f.width), palette::kBackground);

  // A window reaching across the seam shows the periodic image.
  RenderOptions w;
  w.view = ViewMode::Window;
  w.window_x0 = -5;
  w.window_width = 10;
  const FrameLayout LW = frame_layout(Lx, Ly, w);
  const cv::Mat iw = render_frame(s, Lx, Ly, kDrive, 0, w);
  EXPECT_EQ(iw.at<cv::Vec3b>(px_of(LW, 0, -0.15, 14.0)), palette::kSmall);  // disc at 39.85
  EXPECT_EQ(iw.at<cv::Vec3b>(px_of(LW, 0, 0.2, 6.0)), palette::kBig);
  EXPECT_EQ(iw.at<cv::Vec3b>(px_of(LW, 0, -2.0, 6.0)), palette::kFloor);
}

// The origin tick of the tray frame sits at x_tray(t) (mod Lx), to a fraction of a pixel.
TEST(RenderFrame, RulerMovesWithTheTray) {
  const double Lx = 40, Ly = 20;
  const RenderOptions o;
  const FrameLayout L = frame_layout(Lx, Ly, o);
  const cv::Rect f = L.rows[0].floor;
  const int strip_mid = f.y - 3 - 6;  // wall 3 px, ruler 12 px above the floor
  int checked = 0;
  for (double t : {0.0, 0.011, 0.017, 0.029, 0.0333, 0.047}) {
    const double xt = kDrive.position(t);
    if (std::abs(xt) < 0.3) continue;  // too close to the seam to see one tick whole
    const cv::Mat img = render_frame(DiscState{}, Lx, Ly, kDrive, t, o);
    double w = 0, wx = 0;
    for (int i = f.x; i < f.x + f.width; ++i) {
      const cv::Vec3b p = img.at<cv::Vec3b>(strip_mid, i);
      const double red = std::max(0, int(p[2]) - int(p[0]));  // vermillion: R - B
      w += red;
      wx += red * i;
    }
    ASSERT_GT(w, 0) << "no origin tick at t = " << t;
    const double want = L.to_pixel(0, xt < 0 ? xt + Lx : xt, 0).x;
    EXPECT_NEAR(wx / w, want, 0.2) << "t = " << t << ", x_tray = " << xt;
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

TEST(RenderFrame, SpeedColoursFollowViridis) {
  cv::Mat ramp(1, 256, CV_8UC1), lut;
  for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = std::uint8_t(i);
  cv::applyColorMap(ramp, lut, cv::COLORMAP_VIRIDIS);
  RenderOptions o;
  o.color = ColorMode::Speed;
  o.speed_max = 20;
  EXPECT_EQ(disc_color(0, 0, 0, kDrive, 0.1, o), lut.at<cv::Vec3b>(0, 0));
  EXPECT_EQ(disc_color(1, 12, 16, kDrive, 0.1, o), lut.at<cv::Vec3b>(0, 255));  // |v| = 20
  EXPECT_EQ(disc_color(1, 0, 50, kDrive, 0.1, o), lut.at<cv::Vec3b>(0, 255));
  EXPECT_EQ(disc_color(0, 6, 8, kDrive, 0.1, o), lut.at<cv::Vec3b>(0, 128));  // |v| = 10
  // Relative to the tray: a disc moving with the floor is at rest.
  o.speed_frame = SpeedFrame::Tray;
  const double t = 0.01;
  EXPECT_EQ(disc_color(0, kDrive.velocity(t), 0, kDrive, t, o), lut.at<cv::Vec3b>(0, 0));
  // In a frame: the disc centre carries the mapped colour.
  DiscState s;
  add_disc(s, 1, 0.7, 20, 10, kDrive.velocity(t) + 6, 8);
  const FrameLayout L = frame_layout(40, 20, o);
  const cv::Mat img = render_frame(s, 40, 20, kDrive, t, o);
  EXPECT_EQ(img.at<cv::Vec3b>(px_of(L, 0, 20, 10)), lut.at<cv::Vec3b>(0, 128));
}

TEST(RenderFrame, FoldAndWindowOfAWideTray) {
  const double Lx = 320, Ly = 20;
  DiscState s;
  add_disc(s, 0, 1.0, 100.0, 7.0, 0, 0);
  add_disc(s, 1, 0.7, 160.0, 12.0, 0, 0);  // on a fold boundary when rows divide 320 at 160

  RenderOptions fold;
  fold.view = ViewMode::Fold;
  fold.fold_rows = 4;
  fold.max_frame_width = 0;
  const FrameLayout L = frame_layout(Lx, Ly, fold);
  ASSERT_EQ(L.rows.size(), 4u);
  EXPECT_EQ(L.pixels_per_cm, 20);
  EXPECT_EQ(L.size.width % 2, 0);
  EXPECT_EQ(L.size.height % 2, 0);
  for (std::size_t r = 0; r < 4; ++r) {
    EXPECT_EQ(L.rows[r].x0, 80.0 * double(r));
    EXPECT_EQ(L.rows[r].x1, 80.0 * double(r + 1));
    EXPECT_EQ(L.rows[r].floor.width, 1600);
    if (r) {
      EXPECT_GT(L.rows[r].floor.y, L.rows[r - 1].floor.y + L.rows[r - 1].floor.height);
    }
  }
  const cv::Mat img = render_frame(s, Lx, Ly, kDrive, 0, fold);
  EXPECT_EQ(img.at<cv::Vec3b>(px_of(L, 1, 100.0, 7.0)), palette::kBig);
  EXPECT_EQ(img.at<cv::Vec3b>(px_of(L, 1, 159.9, 12.0)), palette::kSmall);  // end of row 1
  EXPECT_EQ(img.at<cv::Vec3b>(px_of(L, 2, 160.1, 12.0)), palette::kSmall);  // start of row 2
  EXPECT_EQ(img.at<cv::Vec3b>(px_of(L, 0, 60.0, 7.0)), palette::kFloor);

  // Automatic rows: the frame closest to 16:9, within the width limit.
  RenderOptions autofold;
  autofold.view = ViewMode::Fold;
  const FrameLayout A = frame_layout(Lx, Ly, autofold);
  EXPECT_GE(A.rows.size(), 2u);
  EXPECT_LE(A.size.width, autofold.max_frame_width);
  const double aspect = double(A.size.width) / A.size.height;
  EXPECT_GT(aspect, 1.2);
  EXPECT_LT(aspect, 2.6);

  // The full length is narrowed to the width limit; a window of Lx/4 is not.
  const FrameLayout F = frame_layout(Lx, Ly, RenderOptions{});
  EXPECT_LE(F.size.width, 1920);
  EXPECT_LT(F.pixels_per_cm, 20);
  EXPECT_EQ(F.size.width % 2, 0);
  RenderOptions win;
  win.view = ViewMode::Window;
  win.window_x0 = 90;
  const FrameLayout W = frame_layout(Lx, Ly, win);
  EXPECT_EQ(W.rows[0].x1 - W.rows[0].x0, 80.0);
  EXPECT_EQ(W.pixels_per_cm, 20);
  const cv::Mat iw = render_frame(s, Lx, Ly, kDrive, 0, win);
  EXPECT_EQ(iw.at<cv::Vec3b>(px_of(W, 0, 100.0, 7.0)), palette::kBig);
  EXPECT_EQ(iw.size(), W.size);
}

// Text as the renderer documents it (Hershey simplex, 0.45, 1 px, anti-aliased,
// ink), drawn alone on the background: the pixels a label must have.
cv::Mat text_alone(cv::Size size, const std::string& s, cv::Point at) {
  cv::Mat img(size, CV_8UC3, cv::Scalar(palette::kBackground[0], palette::kBackground[1],
                                        palette::kBackground[2]));
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(palette::kInk[0], palette::kInk[1], palette::kInk[2]), 1, cv::LINE_AA);
  return img;
}

// The box text s covers with its baseline starting at `at` (cv::getTextSize),
// and a pixel of anti-aliasing around it.
cv::Rect text_rect(const std::string& s, cv::Point at) {
  int base = 0;
  const cv::Size z = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &base);
  return {at.x - 1, at.y - z.height - 1, z.width + 2, z.height + base + 2};
}

bool dark(const cv::Vec3b& p) { return p[0] < 128 && p[1] < 128 && p[2] < 128; }

int dark_pixels(const cv::Mat& img, const cv::Rect& box) {
  int n = 0;
  for (int j = box.y; j < box.y + box.height; ++j)
    for (int i = box.x; i < box.x + box.width; ++i) n += dark(img.at<cv::Vec3b>(j, i));
  return n;
}

// Issue 19: each row of the fold (and the window) says which x-range it shows,
// in the strip above its top ruler; nothing else is drawn in that strip.
TEST(RenderFrame, FoldRowsAreLabelledWithTheirXRange) {
  struct Case {
    double Lx;
    ViewMode view;
    int rows;
    double x0, width;
    std::vector<std::string> want;
  };
  const std::vector<Case> cases = {
      {320, ViewMode::Fold, 4, 0, 0,
       {"x = 0 .. 80 cm", "x = 80 .. 160 cm", "x = 160 .. 240 cm", "x = 240 .. 320 cm"}},
      {40, ViewMode::Fold, 3, 0, 0, {"x = 0 .. 13.33 cm", "x = 13.33 .. 26.67 cm", "x = 26.67 .. 40 cm"}},
      {40, ViewMode::Window, 1, -5, 10, {"x = -5 .. 5 cm"}},
  };
  for (const Case& c : cases) {
    RenderOptions o;
    o.view = c.view;
    o.fold_rows = c.rows;
    o.window_x0 = c.x0;
    o.window_width = c.width;
    o.max_frame_width = 0;
    const FrameLayout L = frame_layout(c.Lx, 20, o);
    const cv::Mat img = render_frame(DiscState{}, c.Lx, 20, kDrive, 0.013, o);
    ASSERT_EQ(L.rows.size(), c.want.size());
    const int ruler = 12, wall = 3;  // at 20 px/cm
    int above = L.overlay_height;    // first free pixel row above this row's strip
    for (std::size_t r = 0; r < L.rows.size(); ++r) {
      const TrayRow& row = L.rows[r];
      EXPECT_EQ(row.label, c.want[r]) << "row " << r;
      const cv::Rect box = text_rect(c.want[r], row.label_at);
      EXPECT_EQ(row.label_box, box);
      EXPECT_EQ(row.label_at.x, row.floor.x);
      // The strip between the row above (or the band) and this row's top ruler.
      const int strip_top = above, strip_bottom = row.floor.y - wall - ruler;
      EXPECT_GE(box.y, strip_top) << c.want[r];
      EXPECT_LE(box.y + box.height, strip_bottom) << c.want[r];
      EXPECT_GE(box.height, 12);  // capitals 10 px: legible
      // The label's pixels are exactly the text alone; the strip around it is background.
      const cv::Mat alone = text_alone(img.size(), c.want[r], row.label_at);
      EXPECT_EQ(cv::norm(img(box), alone(box), cv::NORM_INF), 0.0) << c.want[r];
      EXPECT_GT(dark_pixels(img, box), 10 * int(c.want[r].size()) / 2) << c.want[r];
      int stray = 0;
      for (int j = strip_top; j < strip_bottom; ++j)
        for (int i = 0; i < img.cols; ++i)
          if (!box.contains({i, j})) stray += img.at<cv::Vec3b>(j, i) != palette::kBackground;
      EXPECT_EQ(stray, 0) << c.want[r];
      above = row.floor.y + row.floor.height + wall + ruler;
    }
  }
  // The full view shows the whole length: no label, the top ruler right below the band.
  const FrameLayout F = frame_layout(40, 20, RenderOptions{});
  EXPECT_EQ(F.rows[0].label, "");
  EXPECT_EQ(F.rows[0].floor.y - 3 - 12, F.overlay_height);
}

// Issue 19: every view shows the drive, a double arrow along x in the band
// with "drive: A = 1.2 cm, 12 Hz" beside it, whole and with nothing drawn over it.
TEST(RenderFrame, DriveArrowAndLabelInEveryView) {
  const std::string want = "drive: A = 1.2 cm, 12 Hz";
  for (ViewMode view : {ViewMode::Full, ViewMode::Window, ViewMode::Fold}) {
    for (double Lx : {40.0, 320.0}) {
      for (ColorMode colour : {ColorMode::Species, ColorMode::Speed}) {
        RenderOptions o;
        o.view = view;
        o.color = colour;
        o.overlay_text = "reference | tray 320 x 20 cm | A 1.2 cm, f 12 Hz | Gamma 0.2 | 9999 big + 9999 small";
        const std::string what = "view " + std::to_string(int(view)) + ", Lx " + std::to_string(Lx) +
                                 ", colour " + std::to_string(int(colour));
        const FrameLayout L = frame_layout(Lx, 20, o);
        const cv::Mat img = render_frame(DiscState{}, Lx, 20, kDrive, 0.029, o);
        const cv::Rect a = L.drive_arrow;
        ASSERT_GE(a.width, 30) << what;
        ASSERT_GE(a.height, 8) << what;
        ASSERT_LE(a.y + a.height, L.overlay_height) << what;
        ASSERT_EQ(a & cv::Rect(0, 0, img.cols, img.rows), a) << what;
        // The shaft: the two middle pixel rows are ink between the heads.
        const int mid = a.y + a.height / 2;
        int shaft = 0;
        for (int i = a.x + 10; i < a.x + a.width - 10; ++i)
          shaft += img.at<cv::Vec3b>(mid - 1, i) == palette::kInk && img.at<cv::Vec3b>(mid, i) == palette::kInk;
        EXPECT_EQ(shaft, a.width - 20) << what;
        // A head at each end: ink 2.5 px above and below the axis near the tips,
        // background there in the middle of the shaft.
        for (int i : {a.x + 7, a.x + a.width - 8})
          for (int j : {mid - 3, mid + 2}) EXPECT_TRUE(dark(img.at<cv::Vec3b>(j, i))) << what << " " << i << "," << j;
        for (int j : {mid - 3, mid + 2})
          EXPECT_EQ(img.at<cv::Vec3b>(j, a.x + a.width / 2), palette::kBackground) << what;
        // The tips end the arrow: background one pixel beyond them.
        EXPECT_EQ(img.at<cv::Vec3b>(mid, a.x - 2), palette::kBackground) << what;
        EXPECT_EQ(img.at<cv::Vec3b>(mid, a.x + a.width + 1), palette::kBackground) << what;
        // The text beside it: exactly the text alone, inside the frame.
        EXPECT_GT(L.drive_text_at.x, a.x + a.width);
        const cv::Rect box = text_rect(want, L.drive_text_at);
        ASSERT_EQ(box & cv::Rect(0, 0, img.cols, img.rows), box) << what;
        EXPECT_LE(box.y + box.height, L.overlay_height) << what;
        const cv::Mat alone = text_alone(img.size(), want, L.drive_text_at);
        EXPECT_EQ(cv::norm(img(box), alone(box), cv::NORM_INF), 0.0) << what;
        EXPECT_GT(dark_pixels(img, box), 100) << what;
        // The frame is wide enough for its band (660 px): the rows are centred.
        EXPECT_GE(img.cols, 660) << what;
        const cv::Rect f = L.rows[0].floor;
        EXPECT_LE(std::abs((img.cols - f.x - f.width) - f.x), 1) << what;
      }
    }
  }
  // No drive: no arrow, "drive: none".
  const FrameLayout L = frame_layout(40, 20, RenderOptions{});
  const cv::Mat img = render_frame(DiscState{}, 40, 20, TrayDrive{0.0, 12.0}, 0.029, RenderOptions{});
  EXPECT_EQ(dark_pixels(img, L.drive_arrow), 0);
  const cv::Rect box = text_rect("drive: none", L.drive_text_at);
  EXPECT_EQ(cv::norm(img(box), text_alone(img.size(), "drive: none", L.drive_text_at)(box), cv::NORM_INF), 0.0);
  // Without the band there is no drive mark (thumbnails).
  RenderOptions bare;
  bare.overlay = false;
  EXPECT_TRUE(frame_layout(40, 20, bare).drive_arrow.empty());
}

TEST(RenderFrame, RefusesBadInput) {
  RenderOptions o;
  o.pixels_per_cm = 0;
  EXPECT_THROW(frame_layout(40, 20, o), std::invalid_argument);
  EXPECT_THROW(frame_layout(0, 20, RenderOptions{}), std::invalid_argument);
  RenderOptions huge;
  huge.pixels_per_cm = 100;
  huge.max_frame_width = 0;
  huge.view = ViewMode::Fold;
  huge.fold_rows = 40;
  EXPECT_THROW(frame_layout(320, 20, huge), std::invalid_argument);
  DiscState bad;
  add_disc(bad, 0, 1, 1, 1, 0, 0);
  bad.species.clear();
  EXPECT_THROW(render_frame(bad, 40, 20, kDrive, 0, RenderOptions{}), std::invalid_argument);
}

// A state written to a dump and read back renders to the same bits.
TEST(RenderFrame, FrameFromDumpEqualsFrameFromMemory) {
  Model m;
  m.drive = kDrive;
  const DiscState live = random_mixture(m.Lx, m.Ly, 400, 7);
  ASSERT_GT(live.size(), 300u);
  const std::uint64_t step = 12345;
  const double t = double(step) * m.dt;
  const fs::path p = temp_path("roundtrip.lammpstrj");
  {
    std::ofstream out(p);
    write_dump_frame(out, t, step, m.Lx, m.Ly, live);
  }
  const std::vector<DumpFrame> frames = read_dump(p.string());
  fs::remove(p);
  ASSERT_EQ(frames.size(), 1u);
  for (ColorMode c : {ColorMode::Species, ColorMode::Speed}) {
    RenderOptions o;
    o.color = c;
    o.overlay_text = settings_text("reference", m, live);
    const cv::Mat a = render_frame(live, m, t, o);
    const DumpFrame& f = frames[0];
    const cv::Mat b = render_frame(f.discs, f.Lx, f.Ly, m.drive, f.time, o);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << "colour mode " << int(c);
    // And the frame is not trivially empty: both species are on it.
    int big = 0, small = 0;
    for (auto it = a.begin<cv::Vec3b>(); it != a.end<cv::Vec3b>(); ++it) {
      big += *it == palette::kBig;
      small += *it == palette::kSmall;
    }
    if (c == ColorMode::Species) {
      EXPECT_GT(big, 10000);
      EXPECT_GT(small, 10000);
    }
  }
}

// 993 discs (the stripes scenario) on 40 x 20 cm at the default size, in
// every colour mode, with and without rims: the frame has the layout's size,
// a reused buffer and a fresh frame agree, and one band equals OpenCV's
// thread count. (Its time per frame is benchmark/bench_render.cpp's.)
TEST(RenderFrame, StripesSceneInEveryMode) {
  const Scenario sc =
      load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {});
  DiscState s = build_initial_state(sc);
  ASSERT_EQ(s.size(), 993u);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.vx[i] = 12 * std::sin(0.37 * double(i));
    s.vy[i] = 9 * std::cos(1.3 * double(i));
  }
  const Model m = sc.model();
  cv::Mat img;  // reused across modes, as a video's frames are
  for (ColorMode c : {ColorMode::Species, ColorMode::Speed}) {
    for (double rim : {1.0, 0.0}) {
      RenderOptions o;
      o.color = c;
      o.outline_px = rim;
      o.overlay_text = settings_text("reference", m, s);
      const std::string what = std::string(c == ColorMode::Species ? "species" : "speed") +
                               (rim > 0 ? ", 1 px rim" : ", no rim");
      o.threads = 1;
      render_frame_into(img, s, m.Lx, m.Ly, m.drive, 0.03, o);
      EXPECT_EQ(img.size(), frame_layout(m.Lx, m.Ly, o).size) << what;
      EXPECT_EQ(cv::norm(img, render_frame(s, m, 0.03, o), cv::NORM_INF), 0.0) << what;
      o.threads = 0;
      EXPECT_EQ(cv::norm(img, render_frame(s, m, 0.03, o), cv::NORM_INF), 0.0) << what;
    }
  }
}

}  // namespace
}  // namespace trayseg::test

namespace trayseg::test {
namespace {

// Discs drawn in parallel column bands: the same bits for every band count.
TEST(RenderFrame, SameFrameForAnyThreadCount) {
  const DiscState s = random_mixture(40, 20, 900, 11);
  ASSERT_GT(s.size(), 600u);
  RenderOptions o;
  o.threads = 1;
  const cv::Mat one = render_frame(s, 40, 20, kDrive, 0.021, o);
  for (int threads : {2, 3, 7, 32}) {
    o.threads = threads;
    const cv::Mat many = render_frame(s, 40, 20, kDrive, 0.021, o);
    EXPECT_EQ(cv::norm(one, many, cv::NORM_INF), 0.0) << threads << " bands";
  }
  o.threads = 0;
  EXPECT_EQ(cv::norm(one, render_frame(s, 40, 20, kDrive, 0.021, o), cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace trayseg::test

namespace trayseg::test {
namespace {

// Anti-aliased coverage of a lone disc, in px^2: sum over pixels of the
// fraction of the way from the floor colour to the disc colour (red channel).
double coverage(const cv::Mat& img, const cv::Rect& box) {
  const double floor = palette::kFloor[2], fill = palette::kBig[2];
  double a = 0;
  for (int j = box.y; j < box.y + box.height; ++j)
    for (int i = box.x; i < box.x + box.width; ++i)
      a += (floor - img.at<cv::Vec3b>(j, i)[2]) / (floor - fill);
  return a;
}

// Discs come out with their radius, to a tenth of a pixel, at every scale
// and sub-pixel position. The radius seen is sqrt(anti-aliased area / pi).
// (cv::circle asked for the radius itself draws discs 0.5 px too wide, 15% too
// much area at 7 px, and a diamond below 2.5 px.)
TEST(RenderFrame, DiscRadiusAtAnyScale) {
  for (double ppc : {3.0, 3.7, 4.8, 5.94, 8.0, 14.0, 19.0, 20.0, 29.0, 33.0, 50.0}) {
    RenderOptions o;
    o.pixels_per_cm = ppc;
    o.max_frame_width = 0;
    o.outline_px = 0;
    o.overlay = false;
    o.ruler = false;
    const FrameLayout L = frame_layout(40, 20, o);
    ASSERT_EQ(L.pixels_per_cm, ppc);
    for (double dx : {0.0, 0.13, 0.5, 0.71, 0.9}) {
      DiscState s;
      const double x = 10 + dx / ppc, y = 10 + 0.37 / ppc;
      add_disc(s, 0, 1.0, x, y, 0, 0);
      const cv::Mat img = render_frame(s, 40, 20, kDrive, 0, o);
      const cv::Point c = px_of(L, 0, x, y);
      const int h = int(std::ceil(0.5 * ppc)) + 3;
      const double area = coverage(img, cv::Rect(c.x - h, c.y - h, 2 * h + 1, 2 * h + 1));
      EXPECT_NEAR(std::sqrt(area / kPi), 0.5 * ppc, 0.1)
          << "radius " << 0.5 * ppc << " px, offset " << dx << " px";
    }
  }
}

}  // namespace
}  // namespace trayseg::test
