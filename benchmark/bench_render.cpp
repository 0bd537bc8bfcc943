// Time per frame of the renderer: 993 discs (the stripes scenario) on the
// 40 x 20 cm tray at the default size, in each colour mode, with and without
// disc rims. Formerly the timing bound of RenderPerf in tests/test_render.cpp;
// the aim is "a few ms" of CPU per frame on one thread, 20 ms at most on a
// slow machine (the old bound), to keep a video's render cost small beside
// the simulation.
//
// BM_RenderFrame/<mode>/threads:1 draws in one band on the calling thread: its
// CPU time is the cost of a frame, which other load on the machine does not
// change. BM_RenderFrameAllThreads draws in cv::getNumThreads() bands (the
// default) and reports wall time (UseRealTime).
#include "app/io/scenario.hpp"
#include "app/setup/initial_state.hpp"
#include "render/renderer.hpp"

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>

#include <cmath>
#include <string>

namespace trayseg {
namespace {

struct Scene {
  DiscState discs;
  Model model;
};

// The stripes scenario's initial state, with velocities (for the speed colours).
const Scene& stripes() {
  static const Scene s = [] {
    const Scenario sc =
        load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {});
    Scene r{build_initial_state(sc), sc.model()};
    for (std::size_t i = 0; i < r.discs.size(); ++i) {
      r.discs.vx[i] = 12 * std::sin(0.37 * double(i));
      r.discs.vy[i] = 9 * std::cos(1.3 * double(i));
    }
    return r;
  }();
  return s;
}

// range(0): 0 species, 1 speed colours; range(1): rim width (px).
void render(benchmark::State& state, int threads) {
  const Scene& s = stripes();
  RenderOptions o;
  o.color = state.range(0) == 0 ? ColorMode::Species : ColorMode::Speed;
  o.outline_px = double(state.range(1));
  o.overlay_text = settings_text("reference", s.model, s.discs);
  o.threads = threads;
  cv::Mat img;
  render_frame_into(img, s.discs, s.model.Lx, s.model.Ly, s.model.drive, 0, o);  // warm-up
  int k = 0;
  for (auto _ : state) {
    render_frame_into(img, s.discs, s.model.Lx, s.model.Ly, s.model.drive, 0.01 * k++, o);
    benchmark::DoNotOptimize(img.data);
  }
  state.SetLabel(std::to_string(s.discs.size()) + " discs, " + std::to_string(img.cols) + " x " +
                 std::to_string(img.rows) + " px, " +
                 (o.color == ColorMode::Species ? "species" : "speed") +
                 (o.outline_px > 0 ? ", 1 px rim" : ", no rim"));
  state.counters["frames_per_second"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_RenderFrame(benchmark::State& state) { render(state, 1); }
void BM_RenderFrameAllThreads(benchmark::State& state) {
  render(state, 0);
  state.counters["opencv_threads"] = cv::getNumThreads();
}

BENCHMARK(BM_RenderFrame)
    ->ArgNames({"speed", "rim"})
    ->ArgsProduct({{0, 1}, {1, 0}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderFrameAllThreads)
    ->ArgNames({"speed", "rim"})
    ->ArgsProduct({{0, 1}, {1, 0}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace trayseg
