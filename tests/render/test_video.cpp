// Videos (issue 4, issue 19): H.264 with the frames asked for, the mp4v
// fallback, refusals; the parts of a resumed run joined (without re-encoding
// unless a part is too short for the encoder's B-frame delay),
// a failed join keeping the parts; a run folder rendered to video.mp4.
#include "app/io/dump.hpp"
#include "tests/helpers.hpp"
#include "tests/render/render_support.hpp"
#include "render/renderer.hpp"
#include "app/io/run_folder.hpp"
#include "app/io/scenario.hpp"
#include "render/video.hpp"
#include "app/util/shell.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace trayseg::test {
namespace {

namespace fs = std::filesystem;

// ffprobe's view of the first video stream: key -> value.
std::map<std::string, std::string> probe(const std::string& path) {
  const std::string out = run_capture(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,pix_fmt,width,height,nb_read_frames,duration,avg_frame_rate "
      "-of default=noprint_wrappers=1 " + shell_quote(path) + " 2>&1");
  std::map<std::string, std::string> kv;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  if (kv.empty()) kv["error"] = out.empty() ? "no output (is ffprobe installed?)" : out;
  return kv;
}

TEST(RenderVideo, FfprobeReportsH264FramesAndDuration) {
  const fs::path p = temp_path("h264.mp4");
  fs::remove(p);
  RenderOptions o;
  const FrameLayout L = frame_layout(40, 20, o);
  VideoSink sink;
  const std::string codec = sink.open(p.string(), 24, L.size);
  EXPECT_EQ(codec, "avc1");
  EXPECT_EQ(sink.codec(), codec);
  DiscState s;
  add_disc(s, 0, 1.0, 5, 10, 0, 0);
  add_disc(s, 1, 0.7, 30, 4, 0, 0);
  for (int k = 0; k < 24; ++k) {
    s.x[0] = 5 + 0.7 * k;
    sink.add(render_frame(s, 40, 20, kDrive, k / 24.0, o));
  }
  EXPECT_EQ(sink.frame_count(), 24u);
  sink.close();
  sink.close();
  auto kv = probe(p.string());
  EXPECT_EQ(kv["codec_name"], "h264") << kv["error"];
  EXPECT_EQ(kv["pix_fmt"], "yuv420p");
  EXPECT_EQ(kv["nb_read_frames"], "24");
  EXPECT_EQ(kv["width"], std::to_string(L.size.width));
  EXPECT_EQ(kv["height"], std::to_string(L.size.height));
  EXPECT_EQ(kv["avg_frame_rate"], "24/1");
  ASSERT_FALSE(kv["duration"].empty());
  EXPECT_NEAR(std::stod(kv["duration"]), 1.0, 1e-3);
  fs::remove(p);
}

TEST(RenderVideo, FallsBackToMp4vWhenACodecDoesNotOpen) {
  const fs::path p = temp_path("mp4v.mp4");
  fs::remove(p);
  VideoSink sink;
  // "none" names no encoder: the sink moves on to the next fourcc.
  const std::string codec = sink.open(p.string(), 10, cv::Size(320, 240), {"none", "mp4v"});
  EXPECT_EQ(codec, "mp4v");
  for (int k = 0; k < 10; ++k) sink.add(cv::Mat(240, 320, CV_8UC3, cv::Scalar(20 * k, 100, 50)));
  sink.close();
  auto kv = probe(p.string());
  EXPECT_EQ(kv["codec_name"], "mpeg4") << kv["error"];
  EXPECT_EQ(kv["nb_read_frames"], "10");
  fs::remove(p);
}

TEST(RenderVideo, RefusesOddSizesAndMismatchedFrames) {
  const fs::path p = temp_path("bad.mp4");
  VideoSink sink;
  EXPECT_THROW(sink.open(p.string(), 24, cv::Size(321, 240)), std::invalid_argument);
  EXPECT_THROW(sink.open(p.string(), 0, cv::Size(320, 240)), std::invalid_argument);
  EXPECT_THROW(sink.add(cv::Mat(240, 320, CV_8UC3)), std::logic_error);
  EXPECT_THROW(sink.open((temp_path("no_such_dir") / "x.mp4").string(), 24, cv::Size(320, 240),
                         {"avc1"}),
               std::runtime_error);
  ASSERT_EQ(sink.open(p.string(), 24, cv::Size(320, 240)), "avc1");
  EXPECT_THROW(sink.add(cv::Mat(240, 322, CV_8UC3)), std::invalid_argument);
  EXPECT_THROW(sink.add(cv::Mat(240, 320, CV_8UC1)), std::invalid_argument);
  sink.close();
  fs::remove(p);
}

// `n` frames of one grey level at 24 fps into path.
void write_grey_video(const fs::path& path, int n, int grey) {
  VideoSink sink;
  ASSERT_EQ(sink.open(path.string(), 24, cv::Size(320, 240)), "avc1");
  for (int k = 0; k < n; ++k) sink.add(cv::Mat(240, 320, CV_8UC3, cv::Scalar(grey, grey, grey)));
}

// Mean grey level of every frame of a video, decoded by OpenCV.
std::vector<double> frame_greys(const fs::path& path) {
  cv::VideoCapture cap(path.string(), cv::CAP_FFMPEG);
  std::vector<double> g;
  cv::Mat f;
  while (cap.read(f)) g.push_back(cv::mean(f)[0]);
  return g;
}

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

// Issue 19: a resumed run's video.mp4 + video_part2.mp4 joined into one
// video.mp4, without re-encoding: the sum of the frames, in order; the
// second part removed. The folder's name needs quoting in the shell.
TEST(RenderVideo, JoinPartsIntoOneVideo) {
  const fs::path dir = temp_path("join dir 'q' $x");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path a = dir / "video.mp4", b = dir / "video_part2.mp4", c = dir / "video_part3.mp4";
  write_grey_video(a, 24, 40);
  write_grey_video(b, 12, 200);
  write_grey_video(c, 0, 0);  // a part closed before its first frame
  ASSERT_EQ(probe(a.string())["nb_read_frames"], "24");
  ASSERT_EQ(probe(b.string())["nb_read_frames"], "12");
  ASSERT_TRUE(fs::is_regular_file(c));
  std::vector<double> before = frame_greys(a);
  const std::vector<double> second = frame_greys(b);
  before.insert(before.end(), second.begin(), second.end());
  ASSERT_EQ(before.size(), 36u);
  const JoinResult r = join_video_parts({a.string(), b.string(), c.string()}, a.string());
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.message, "");
  auto kv = probe(a.string());
  EXPECT_EQ(kv["codec_name"], "h264") << kv["error"];
  EXPECT_EQ(kv["nb_read_frames"], "36");
  EXPECT_EQ(kv["width"], "320");
  EXPECT_EQ(kv["avg_frame_rate"], "24/1");
  ASSERT_FALSE(kv["duration"].empty());
  EXPECT_NEAR(std::stod(kv["duration"]), 1.5, 1e-3);
  // In order, 24 dark frames, then 12 light ones, and not re-encoded: each
  // decodes to the same pixels as in its part.
  const std::vector<double> g = frame_greys(a);
  ASSERT_EQ(g.size(), 36u);
  for (std::size_t k = 0; k < g.size(); ++k) {
    EXPECT_EQ(g[k], before[k]) << "frame " << k;
    EXPECT_EQ(g[k] < 120, k < 24) << "frame " << k << ": grey " << g[k];
  }
  // The other parts are gone, no temporary file is left.
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"video.mp4"});
  // One part that is the target: nothing to do.
  const JoinResult same = join_video_parts({a.string()}, a.string());
  EXPECT_TRUE(same.ok) << same.message;
  EXPECT_EQ(probe(a.string())["nb_read_frames"], "36");
  fs::remove_all(dir);
}

// A part of one or two frames has no B-frame delay, the next part has: the
// packets cannot be copied ("Non-monotonous DTS", seen when a run is
// interrupted after its first frame), so the join encodes them again. The
// frames stay in order, each within one grey level of its part's.
TEST(RenderVideo, JoinsAPartTooShortForItsBFrameDelay) {
  for (const int first : {1, 2}) {
    SCOPED_TRACE(first);
    const fs::path dir = temp_path("join short " + std::to_string(first));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path a = dir / "video.mp4", b = dir / "video_part2.mp4";
    write_grey_video(a, first, 40);
    write_grey_video(b, 12, 200);
    std::vector<double> before = frame_greys(a);
    const std::vector<double> second = frame_greys(b);
    before.insert(before.end(), second.begin(), second.end());
    ASSERT_EQ(before.size(), std::size_t(first + 12));
    const JoinResult r = join_video_parts({a.string(), b.string()}, a.string());
    ASSERT_TRUE(r.ok) << r.message;
    auto kv = probe(a.string());
    EXPECT_EQ(kv["codec_name"], "h264") << kv["error"];
    EXPECT_EQ(kv["nb_read_frames"], std::to_string(first + 12));
    const std::vector<double> g = frame_greys(a);
    ASSERT_EQ(g.size(), std::size_t(first + 12));
    // Encoded again: each frame decodes to its part's grey within one level.
    for (std::size_t k = 0; k < g.size(); ++k) EXPECT_NEAR(g[k], before[k], 1.0) << "frame " << k;
    EXPECT_EQ(files_in(dir), std::vector<std::string>{"video.mp4"});
    fs::remove_all(dir);
  }
}

// A failed join changes nothing: ffmpeg missing, a part that is no video, a
// missing part. None throws.
TEST(RenderVideo, FailedJoinKeepsThePartsAndTheTarget) {
  const fs::path dir = temp_path("join_fail");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path a = dir / "video.mp4", b = dir / "video_part2.mp4";
  write_grey_video(a, 10, 40);
  write_grey_video(b, 5, 200);
  const auto size_a = fs::file_size(a), size_b = fs::file_size(b);
  auto unchanged = [&](const std::string& what) {
    EXPECT_EQ(files_in(dir), (std::vector<std::string>{"video.mp4", "video_part2.mp4"})) << what;
    EXPECT_EQ(fs::file_size(a), size_a) << what;
    EXPECT_EQ(fs::file_size(b), size_b) << what;
    EXPECT_EQ(probe(a.string())["nb_read_frames"], "10") << what;
  };
  // Tools: none; ffprobe only; an ffmpeg that fails; one that writes nothing.
  const fs::path none = temp_path("join_no_tools"), tools = temp_path("join_tools");
  fs::remove_all(tools);
  fs::create_directories(tools);
  std::string ffprobe = run_capture("command -v ffprobe");
  while (!ffprobe.empty() && ffprobe.back() == '\n') ffprobe.pop_back();
  ASSERT_FALSE(ffprobe.empty());
  fs::create_symlink(ffprobe, tools / "ffprobe");
  for (const fs::path& d : {none, tools}) {
    const JoinResult missing = join_video_parts({a.string(), b.string()}, a.string(), d.string());
    EXPECT_FALSE(missing.ok);
    const std::string prog = d == none ? "/ffprobe" : "/ffmpeg";
    EXPECT_NE(missing.message.find(prog + " not found"), std::string::npos) << missing.message;
    unchanged("no " + prog);
  }
  auto fake_ffmpeg = [&](const std::string& body) {
    std::ofstream(tools / "ffmpeg") << "#!/bin/sh\n" << body << "\n";
    fs::permissions(tools / "ffmpeg", fs::perms::owner_all);
  };
  fake_ffmpeg("echo 'boom' >&2; exit 1");
  const JoinResult failing = join_video_parts({a.string(), b.string()}, a.string(), tools.string());
  EXPECT_FALSE(failing.ok);
  EXPECT_NE(failing.message.find("exit status 1): boom"), std::string::npos) << failing.message;
  unchanged("ffmpeg fails");
  fake_ffmpeg("exit 0");  // "succeeds" without writing
  const JoinResult silent = join_video_parts({a.string(), b.string()}, a.string(), tools.string());
  EXPECT_FALSE(silent.ok);
  unchanged("ffmpeg writes nothing");
  // "Succeeds" writing only the first part to its output (the last argument):
  // the frame count finds it out.
  fake_ffmpeg("for x in \"$@\"; do out=$x; done; cp " + shell_quote(a.string()) + " \"$out\"");
  const JoinResult short_join = join_video_parts({a.string(), b.string()}, a.string(), tools.string());
  EXPECT_FALSE(short_join.ok);
  EXPECT_NE(short_join.message.find("has 10 frames, the parts 15"), std::string::npos) << short_join.message;
  unchanged("ffmpeg writes the first part only");
  fs::remove_all(tools);

  const fs::path junk = dir / "junk.mp4";
  std::ofstream(junk) << "not a video\n";
  const JoinResult bad = join_video_parts({a.string(), junk.string()}, a.string());
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.message.find("junk.mp4"), std::string::npos) << bad.message;
  fs::remove(junk);
  unchanged("a part that is no video");

  const JoinResult gone = join_video_parts({a.string(), (dir / "video_part3.mp4").string()}, a.string());
  EXPECT_FALSE(gone.ok);
  EXPECT_NE(gone.message.find("video_part3.mp4"), std::string::npos) << gone.message;
  const JoinResult twice = join_video_parts({a.string(), a.string()}, a.string());
  EXPECT_FALSE(twice.ok);
  EXPECT_FALSE(join_video_parts({}, a.string()).ok);
  unchanged("a missing part");
  fs::remove_all(dir);
}

// A run folder to video.mp4; its PNG snapshot equals the frame rendered live.
TEST(RenderRunFolder, VideoFromDumpAndSnapshotEqualToLiveFrame) {
  const fs::path dir = temp_path("run");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Scenario sc = parse_scenario(
      "[run]\nduration = 1.0\n[species.big]\ncount = 60\n[species.small]\ncount = 150\n",
      "render.toml", {});
  std::ofstream(dir / "scenario.toml") << sc.to_toml();
  const Model m = sc.model();
  DiscState live = random_mixture(m.Lx, m.Ly, 210, 3);
  const int nframes = 7;
  {
    std::ofstream dump(dir / "dump.lammpstrj");
    for (int k = 0; k < nframes; ++k) {
      if (k) for (std::size_t i = 0; i < live.size(); ++i) live.x[i] = std::fmod(live.x[i] + 0.37, m.Lx);
      const std::uint64_t step = std::uint64_t(k) * 1000;
      write_dump_frame(dump, double(step) * m.dt, step, m.Lx, m.Ly, live);
    }
  }
  RunRenderOptions ro;
  ro.fps = 7;
  const RunRenderResult r = render_run_folder(dir.string(), ro);
  EXPECT_EQ(r.frames, std::size_t(nframes));
  EXPECT_EQ(r.codec, "avc1");
  EXPECT_EQ(r.video_path, (dir / "video.mp4").string());
  auto kv = probe(r.video_path);
  EXPECT_EQ(kv["codec_name"], "h264") << kv["error"];
  EXPECT_EQ(kv["nb_read_frames"], std::to_string(nframes));
  EXPECT_NEAR(std::stod(kv["duration"].empty() ? "0" : kv["duration"]), 1.0, 1e-3);

  const cv::Mat png = cv::imread(r.snapshot_path, cv::IMREAD_COLOR);
  ASSERT_FALSE(png.empty()) << r.snapshot_path;
  RenderOptions o = ro.frame;
  o.overlay_text = settings_text(sc.backend, m, live);
  EXPECT_NE(o.overlay_text.find("reference | tray 40 x 20 cm | A 1.2 cm, f 12 Hz"),
            std::string::npos) << o.overlay_text;
  const cv::Mat want = render_frame(live, m, double(nframes - 1) * 1000 * m.dt, o);
  ASSERT_EQ(png.size(), want.size());
  EXPECT_EQ(cv::norm(png, want, cv::NORM_INF), 0.0);

  // Every other frame, no snapshot.
  ro.stride = 2;
  ro.snapshot.clear();
  ro.video = "every_other.mp4";
  const RunRenderResult r2 = render_run_folder(dir.string(), ro);
  EXPECT_EQ(r2.frames, 4u);
  EXPECT_EQ(probe(r2.video_path)["nb_read_frames"], "4");
  fs::remove_all(dir);
  EXPECT_THROW(render_run_folder(dir.string(), ro), std::runtime_error);
}

}  // namespace
}  // namespace trayseg::test
