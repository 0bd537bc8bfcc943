#include "render/video.hpp"

#include <stdexcept>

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
