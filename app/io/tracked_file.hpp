// An output file whose written prefix is known (length and CRC-32), so that
// a checkpoint can record it and a resumed run can cut the file back to it.
#pragma once

#include "app/io/checkpoint.hpp"

#include <filesystem>
#include <fstream>
#include <string>

namespace trayseg {

class TrackedFile {
 public:
  // A new, empty file; throws std::runtime_error naming it.
  void create(const std::filesystem::path& p);
  // Cuts the file back to `m` (checked by the caller) and appends after it.
  void continue_at(const std::filesystem::path& p, const OutputMark& m);
  // Throws std::runtime_error naming the file when the write fails.
  void write(const std::string& s);
  // Everything written so far is on the disk.
  void sync();
  void close();
  const OutputMark& mark() const { return mark_; }

 private:
  std::filesystem::path path_;
  std::ofstream out_;
  OutputMark mark_;
};

}  // namespace trayseg
