// mp4 output through cv::VideoWriter (FFmpeg backend), and the join of the
// mp4 parts of a resumed run into one file (ffmpeg).
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace trayseg {

// Codecs tried in order by VideoSink::open: H.264 ('avc1', yuv420p: plays in
// browsers), then MPEG-4 part 2 ('mp4v') when no H.264 encoder opens.
inline const std::vector<std::string> kDefaultFourccs = {"avc1", "mp4v"};

class VideoSink {
 public:
  VideoSink() = default;
  VideoSink(const VideoSink&) = delete;
  VideoSink& operator=(const VideoSink&) = delete;
  ~VideoSink();

  // Opens `path` for frames of `size` (px; width and height even and > 0) at
  // `fps` frames per second. Tries each fourcc in turn and returns the one that
  // opened ("avc1" or "mp4v"); throws std::runtime_error naming the path and the
  // codecs tried when none opens, std::invalid_argument on a bad size or fps.
  // An open sink is closed first.
  std::string open(const std::string& path, double fps, cv::Size size,
                   const std::vector<std::string>& fourccs = kDefaultFourccs);
  // One frame: CV_8UC3 BGR of exactly the size given to open(); throws
  // std::invalid_argument otherwise, std::logic_error when not open.
  void add(const cv::Mat& frame);
  // Finishes the file (also done by the destructor). Safe to call twice.
  void close();

  bool is_open() const { return writer_.isOpened(); }
  const std::string& codec() const { return codec_; }  // "" before open()
  const std::string& path() const { return path_; }
  std::size_t frame_count() const { return frames_; }
  cv::Size size() const { return size_; }
  double fps() const { return fps_; }

 private:
  cv::VideoWriter writer_;
  std::string codec_, path_;
  cv::Size size_;
  double fps_ = 0;
  std::size_t frames_ = 0;
};

struct JoinResult {
  bool ok = false;      // target holds every part's frames, in order
  std::string message;  // not ok: why (nothing was changed); ok: "" or a part that could
                        // not be removed afterwards
};

// Joins the mp4 `parts`, in this order, into `target` without re-encoding
// (ffmpeg's concat demuxer with -c copy), e.g. {"run/video.mp4",
// "run/video_part2.mp4"} into "run/video.mp4". The parts must share codec,
// frame size and frame rate, as the parts of one resumed run do; a part without
// frames (a valid mp4 closed before its first frame) is skipped. ffmpeg writes
// a hidden temporary file beside target; when ffprobe finds in it the sum of
// the parts' frames, it is renamed over target (atomic: a reader sees the old
// file or the whole new one), and only then are the parts other than target
// removed. On failure (a part missing or unreadable, ffmpeg or ffprobe not
// installed or failing, a frame count that does not add up) the message says
// which and why, and the parts and target are left as they were. One part
// equal to target: nothing to do. ffmpeg and ffprobe are run through the
// shell (paths quoted) from `tools_dir`, or from PATH when it is "". Does not
// throw for these failures.
JoinResult join_video_parts(const std::vector<std::string>& parts, const std::string& target,
                            const std::string& tools_dir = "");

// Frames of an mp4 as ffprobe counts them (packets, no decoding); -1 when
// the file is no readable video or ffprobe is missing. ffprobe comes from
// `tools_dir`, or from PATH when it is "".
long long video_frame_count(const std::string& path, const std::string& tools_dir = "");

}  // namespace trayseg
