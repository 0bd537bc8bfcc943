// `trayseg render`: a run folder's dump to a video (app/io/run_folder.hpp).
#include "app/cli/commands.hpp"
#include "app/cli/option_checks.hpp"
#include "app/driver/run.hpp"
#include "app/driver/run_observers.hpp"
#include "app/io/run_folder.hpp"
#include "app/io/scenario.hpp"

#include <iostream>
#include <memory>
#include <string>

namespace trayseg::cli {

namespace {

struct RenderCommand {
  std::string dir;
  RunRenderOptions render;
  double fps = 0;  // frames per second (1/s); 0 = the scenario's video.fps
};

int render_command(RenderCommand o) {
  try {
    // The [video] keys of the run's resolved scenario; its init.file may have moved.
    check_render_video_name(o.render.video);
    const Scenario s = load_scenario(run_folder_scenario(o.dir), {}, nullptr, /*check_files=*/false);
    o.render.frame = render_options(s);
    o.render.fps = o.fps > 0 ? o.fps : s.video_fps;
    const auto r = render_run_folder(o.dir, o.render);
    std::cerr << "wrote " << r.video_path << ": " << r.frames << " frames, " << r.codec << ", "
              << r.size.width << "x" << r.size.height << ", " << r.ms_per_frame << " ms per frame; "
              << r.snapshot_path << ": the last frame\n";
    return kExitOk;
  } catch (const RenderInputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace

Subcommand add_render(CLI::App& app) {
  auto o = std::make_shared<RenderCommand>();
  auto* c = app.add_subcommand(
      "render", "render a run folder's dump to render.mp4 (one frame per dump frame) and last_frame.png");
  c->add_option("dir", o->dir, "run folder")->required()->check(CLI::ExistingDirectory);
  c->add_option("--fps", o->fps, "frames per second (default: the scenario's video.fps)")->check(positive_real());
  c->add_option("--stride", o->render.stride, "use every n-th dump frame")->check(positive_int());
  o->render.video = "render.mp4";  // never replaces the video.mp4 written live by run
  c->add_option("--video", o->render.video, "file name of the video inside the folder (default render.mp4; "
                                            "never the run's own video.mp4 or video_part<k>.mp4)");
  return {c, [o] { return render_command(*o); }};
}

}  // namespace trayseg::cli
