#include "render/video.hpp"

#include "app/util/shell.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

namespace trayseg {

VideoSink::~VideoSink() { close(); }

std::string VideoSink::open(const std::string& path, double fps, cv::Size size,
                            const std::vector<std::string>& fourccs) {
  close();
  if (size.width <= 0 || size.height <= 0 || size.width % 2 || size.height % 2)
    throw std::invalid_argument("video: frame size " + std::to_string(size.width) + " x " +
                                std::to_string(size.height) +
                                " px: width and height must be even and > 0 (yuv420p)");
  if (!(fps > 0) || fps > 1000)
    throw std::invalid_argument("video: fps must be in (0, 1000] frames per second");
  std::string tried;
  for (const std::string& cc : fourccs) {
    if (cc.size() != 4) throw std::invalid_argument("video: fourcc '" + cc + "' is not 4 characters");
    tried += (tried.empty() ? "" : ", ") + cc;
    const int code = cv::VideoWriter::fourcc(cc[0], cc[1], cc[2], cc[3]);
    try {
      if (writer_.open(path, cv::CAP_FFMPEG, code, fps, size, true) && writer_.isOpened()) {
        codec_ = cc;
        path_ = path;
        size_ = size;
        fps_ = fps;
        frames_ = 0;
        return codec_;
      }
    } catch (const cv::Exception&) {
      // try the next codec
    }
    writer_.release();
  }
  throw std::runtime_error(path + ": cannot open a video writer (FFmpeg) with codec " + tried);
}

void VideoSink::add(const cv::Mat& frame) {
  if (!writer_.isOpened()) throw std::logic_error("video: add() on a sink that is not open");
  if (frame.size() != size_ || frame.type() != CV_8UC3)
    throw std::invalid_argument("video: frame is " + std::to_string(frame.cols) + " x " +
                                std::to_string(frame.rows) + " px, type " +
                                std::to_string(frame.type()) + "; the sink takes CV_8UC3 " +
                                std::to_string(size_.width) + " x " +
                                std::to_string(size_.height));
  writer_.write(frame);
  ++frames_;
}

void VideoSink::close() {
  if (writer_.isOpened()) writer_.release();
}

}  // namespace trayseg

namespace trayseg {

namespace {

namespace fs = std::filesystem;

// One line of an ffconcat list: the path in single quotes, a ' as '\''.
std::string concat_entry(const fs::path& p) {
  std::string q = "file '";
  for (char c : p.string()) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'\n";
}

// Runs cmd through the shell: its exit status (-1 if it did not run or was
// killed) and its output (stdout and, if cmd redirects it, stderr).
int run_shell(const std::string& cmd, std::string& out) {
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  return status == -1 || !WIFEXITED(status) ? -1 : WEXITSTATUS(status);
}

// A program's messages on one line, at most the last 400 characters.
std::string one_line(const std::string& out) {
  std::string t = out.size() > 400 ? "..." + out.substr(out.size() - 400) : out;
  for (char& c : t)
    if (c == '\n' || c == '\r') c = ' ';
  while (!t.empty() && t.back() == ' ') t.pop_back();
  return t.empty() ? "no message" : t;
}

fs::path same_file_key(const fs::path& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(p, ec);
  return ec ? fs::absolute(p) : c;
}

struct Count {
  long long packets = -1;  // video packets (= frames) of the file; -1: not read
  std::string error;       // why not
};

// Video packets of an mp4 as ffprobe demuxes them (no decoding): its frames.
// A valid mp4 without frames (a sink closed before its first frame) has no
// video stream: 0.
Count count_packets(const std::string& ffprobe, const fs::path& p) {
  Count c;
  std::string out;
  const int rc = run_shell(shell_quote(ffprobe) +
                               " -v error -select_streams v:0 -count_packets -show_entries "
                               "stream=nb_read_packets -of csv=p=0 " +
                               shell_quote(p.string()) + " 2>&1",
                           out);
  if (rc == 126 || rc == 127) {
    c.error = ffprobe + " not found or not executable (Debian: apt-get install ffmpeg)";
    return c;
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  if (rc != 0 || out.find_first_not_of("0123456789") != std::string::npos) {
    c.error = p.string() + ": not a readable video (ffprobe: " + one_line(out) + ")";
    return c;
  }
  c.packets = out.empty() ? 0 : std::stoll(out);
  return c;
}

}  // namespace

long long video_frame_count(const std::string& path, const std::string& tools_dir) {
  return count_packets(tools_dir.empty() ? "ffprobe" : (fs::path(tools_dir) / "ffprobe").string(), path).packets;
}

JoinResult join_video_parts(const std::vector<std::string>& parts, const std::string& target,
                            const std::string& tools_dir) {
  JoinResult r;
  auto fail = [&](const std::string& why) {
    r.message = "joining videos into " + target + ": " + why + "; the parts are kept";
    return r;
  };
  const std::string ffmpeg = tools_dir.empty() ? "ffmpeg" : (fs::path(tools_dir) / "ffmpeg").string();
  const std::string ffprobe =
      tools_dir.empty() ? "ffprobe" : (fs::path(tools_dir) / "ffprobe").string();
  if (parts.empty()) return fail("no parts given");
  const fs::path key = same_file_key(target);
  std::vector<fs::path> keys;
  for (const std::string& part : parts) {
    std::error_code ec;
    if (!fs::is_regular_file(part, ec)) return fail(part + ": no such file");
    keys.push_back(same_file_key(part));
    if (std::count(keys.begin(), keys.end(), keys.back()) > 1) return fail(part + " is given twice");
  }
  if (parts.size() == 1 && keys[0] == key) {
    r.ok = true;
    return r;
  }
  // Frames of each part, to check the joined file against (and a clear
  // message for a part that is no video).
  long long total = 0;
  std::vector<fs::path> with_frames;
  for (const fs::path& k : keys) {
    const Count c = count_packets(ffprobe, k);
    if (c.packets < 0) return fail(c.error);
    total += c.packets;
    if (c.packets > 0) with_frames.push_back(k);
  }
  if (with_frames.empty()) return fail("no part has a frame");
  const fs::path dir = key.parent_path();
  const std::string stem = "." + key.filename().string() + ".join-" + std::to_string(::getpid());
  const fs::path list = dir / (stem + ".txt"), tmp = dir / (stem + ".mp4");
  std::error_code ec;
  {
    std::ofstream f(list);
    f << "ffconcat version 1.0\n";
    for (const fs::path& k : with_frames) f << concat_entry(k);
    if (!f) {
      fs::remove(list, ec);
      return fail("cannot write " + list.string());
    }
  }
  // -xerror: stop at the first error (ffmpeg otherwise skips a part it cannot read).
  std::string out;
  const int rc = run_shell(shell_quote(ffmpeg) +
                               " -nostdin -hide_banner -loglevel error -xerror -y -f concat "
                               "-safe 0 -i " + shell_quote(list.string()) + " -c copy -f mp4 " +
                               shell_quote(tmp.string()) + " 2>&1",
                           out);
  fs::remove(list, ec);
  if (rc == 126 || rc == 127) {
    fs::remove(tmp, ec);
    return fail(ffmpeg + " not found or not executable (Debian: apt-get install ffmpeg)");
  }
  if (rc != 0) {
    fs::remove(tmp, ec);
    return fail(ffmpeg + " failed (exit status " + std::to_string(rc) + "): " + one_line(out));
  }
  const Count joined = count_packets(ffprobe, tmp);
  if (joined.packets != total) {
    fs::remove(tmp, ec);
    return fail(joined.packets < 0 ? joined.error
                                   : "the joined file has " + std::to_string(joined.packets) +
                                         " frames, the parts " + std::to_string(total));
  }
  fs::rename(tmp, key, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return fail("cannot rename the joined file over it: " + ec.message());
  }
  r.ok = true;
  for (const fs::path& k : keys) {
    if (k == key) continue;
    if (!fs::remove(k, ec) || ec)
      r.message += (r.message.empty() ? "" : "; ") + k.string() + ": joined but not removed" +
                   (ec ? " (" + ec.message() + ")" : "");
  }
  return r;
}

}  // namespace trayseg
