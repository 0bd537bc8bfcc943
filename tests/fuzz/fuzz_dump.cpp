// libFuzzer target: the dump reader (app/io/dump.cpp, read_dump).
//
// Input: the bytes of a dump file, written to a private temporary file.
// Oracles: (1) a refusal is a std::runtime_error whose message begins with
// the file's path; any other exception, crash, hang or runaway allocation is
// a finding. (2) Every frame that is accepted, written again with
// write_dump_frame, reads back with the same numbers.
#include "app/io/dump.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

namespace {

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_dump finding: %s\n", what.c_str());
  std::abort();
}

const std::string& scratch() {
  static const std::string path = [] {
    char name[] = "/tmp/trayseg_fuzz_dump_XXXXXX";
    const int fd = ::mkstemp(name);
    if (fd < 0) finding("mkstemp failed");
    ::close(fd);
    return std::string(name);
  }();
  return path;
}

bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

void write_file(const std::string& path, const char* data, std::size_t size) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(data, std::streamsize(size));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratch();
  write_file(path, reinterpret_cast<const char*>(data), size);
  std::vector<trayseg::DumpFrame> frames;
  try {
    frames = trayseg::read_dump(path);
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    if (msg.rfind(path, 0) != 0 || msg.size() < path.size() + 10) finding("unclear refusal: '" + msg + "'");
    return 0;
  } catch (const std::exception& e) {
    finding(std::string("not a std::runtime_error naming the file: ") + typeid(e).name() + ": " + e.what());
  }
  // Round trip of what was accepted.
  std::ostringstream os;
  for (const auto& f : frames) trayseg::write_dump_frame(os, f.time, f.step, f.Lx, f.Ly, f.discs);
  const std::string again = os.str();
  write_file(path, again.data(), again.size());
  std::vector<trayseg::DumpFrame> back;
  try {
    back = trayseg::read_dump(path);
  } catch (const std::exception& e) {
    finding(std::string("a dump written by write_dump_frame is refused: ") + e.what());
  }
  if (back.size() != frames.size()) finding("round trip changed the number of frames");
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto &a = frames[k], &b = back[k];
    bool ok = a.step == b.step && same(a.time, b.time) && same(a.Lx, b.Lx) && same(a.Ly, b.Ly) &&
              a.discs.size() == b.discs.size();
    for (std::size_t i = 0; ok && i < a.discs.size(); ++i)
      ok = same(a.discs.x[i], b.discs.x[i]) && same(a.discs.y[i], b.discs.y[i]) &&
           same(a.discs.vx[i], b.discs.vx[i]) && same(a.discs.vy[i], b.discs.vy[i]) &&
           same(a.discs.diameter[i], b.discs.diameter[i]) && a.discs.species[i] == b.discs.species[i];
    if (!ok) finding("round trip changed frame " + std::to_string(k));
  }
  return 0;
}
