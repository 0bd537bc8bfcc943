#include "app/io/tracked_file.hpp"

#include <stdexcept>

namespace trayseg {

namespace fs = std::filesystem;

void TrackedFile::create(const fs::path& p) {
  path_ = p;
  out_.open(p, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(p.string() + ": cannot create");
  mark_ = {};
}

void TrackedFile::continue_at(const fs::path& p, const OutputMark& m) {
  path_ = p;
  fs::resize_file(p, m.bytes);
  out_.open(p, std::ios::binary | std::ios::app);
  if (!out_) throw std::runtime_error(p.string() + ": cannot open for appending");
  mark_ = m;
}

void TrackedFile::write(const std::string& s) {
  out_.write(s.data(), std::streamsize(s.size()));
  if (!out_) throw std::runtime_error(path_.string() + ": write failed (disk full?)");
  mark_.crc = crc32(s.data(), s.size(), mark_.crc);
  mark_.bytes += s.size();
}

void TrackedFile::sync() {
  out_.flush();
  if (!out_) throw std::runtime_error(path_.string() + ": write failed (disk full?)");
  sync_file(path_);
}

void TrackedFile::close() {
  if (out_.is_open()) out_.close();
}

}  // namespace trayseg
