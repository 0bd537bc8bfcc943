// The videos of `trayseg compare` (compare_parts.hpp).
#include "app/driver/run_observers.hpp"
#include "app/studies/compare_parts.hpp"
#include "app/util/format.hpp"
#include "render/compare_frames.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>

namespace trayseg::compare_detail {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

CompareVideos::CompareVideos(const Scenario& s, const Model& m, const std::filesystem::path& out, bool video,
                             bool overlay)
    : ropt_(render_options(s)), fps_(s.video_fps), speedup_(s.video_speedup) {
  layout_ = frame_layout(m.Lx, m.Ly, ropt_);
  stacked_ = 2 * layout_.size.width > 1920;
  oopt_ = ropt_;
  oopt_.outline_px = 0;  // rims only on the Box2D rings
  if (!video) return;
  try {
    const cv::Size both = stacked_ ? cv::Size(layout_.size.width, 2 * layout_.size.height)
                                   : cv::Size(2 * layout_.size.width, layout_.size.height);
    const std::string c1 = video_.open((out / "compare.mp4").string(), fps_, both);
    const std::string c2 = overlay ? overlay_.open((out / "compare_overlay.mp4").string(), fps_, layout_.size) : c1;
    if (c1 != "avc1" || c2 != "avc1")
      std::cerr << "warning: H.264 (avc1) is not available; videos are written as " << c1 << "\n";
  } catch (const std::exception& e) {
    std::cerr << "warning: no video: " << e.what() << "\n";
    video_.close();
    overlay_.close();
  }
}

void CompareVideos::pair(double t, const Model& mr, const DiscState& ref, const std::string& ref_label,
                         const Model& mb, const DiscState& b2d, const std::string& b2d_label) {
  const auto r0 = Clock::now();
  RenderOptions a = ropt_, b = ropt_;
  a.overlay_text = settings_text(ref_label, mr, ref);
  b.overlay_text = settings_text(b2d_label, mb, b2d);
  const cv::Mat fa = render_frame(ref, mr, t, a);
  const cv::Mat fb = render_frame(b2d, mb, t, b);
  video_.add(side_by_side(fa, fb, stacked_));
  render_seconds_ += seconds_since(r0);
}

void CompareVideos::overlay(double t, const Model& m, const DiscState& ref, const DiscState& b2d,
                            const PositionDifference& pd, double Db) {
  const auto r0 = Clock::now();
  RenderOptions a = oopt_;
  a.overlay_text = "overlay: filled = reference, black rings = Box2D | mean |dr| " +
                   format_number(pd.mean / Db, "%.3g") + " D_b, max " + format_number(pd.max / Db, "%.3g") +
                   " D_b";
  cv::Mat f = render_frame(ref, m, t, a);
  draw_rings(f, layout_, b2d, kCompareInk);
  overlay_.add(f);
  render_seconds_ += seconds_since(r0);
}

nlohmann::ordered_json CompareVideos::close(double overlay_speedup) {
  nlohmann::ordered_json files = nlohmann::ordered_json::object();
  const std::size_t video_frames = video_.frame_count(), overlay_frames = overlay_.frame_count();
  const std::string codec = video_.codec(), overlay_codec = overlay_.codec();
  video_.close();
  overlay_.close();
  if (!codec.empty())
    files["video"] = {{"file", "compare.mp4"}, {"codec", codec}, {"frames", video_frames}, {"fps", fps_},
                      {"speedup", speedup_},
                      {"layout", stacked_ ? "stacked: reference on top, Box2D below"
                                          : "side by side: reference left, Box2D right"}};
  if (!overlay_codec.empty())
    files["overlay_video"] = {{"file", "compare_overlay.mp4"}, {"codec", overlay_codec},
                              {"frames", overlay_frames}, {"fps", fps_}, {"speedup", overlay_speedup},
                              {"content", "reference filled, Box2D as black rings; from t = 0 to "
                                          "the first frame after the decorrelation time"}};
  return files;
}

}  // namespace trayseg::compare_detail
