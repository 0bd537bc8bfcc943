#include "app/io/checkpoint.hpp"

#include "physics/blob.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>

#ifndef TRAYSEG_VERSION
#define TRAYSEG_VERSION "unknown"
#endif

namespace trayseg {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'T', 'R', 'A', 'Y', 'S', 'G', 'C', 'K'};
constexpr std::size_t kHeaderSize = 32;
// Upper bounds of a plausible payload: strings (bytes) and the whole file.
constexpr std::uint64_t kMaxString = 1u << 24;
constexpr std::uint64_t kMaxPayload = std::uint64_t(1) << 36;

const std::array<std::uint32_t, 256>& crc_table() {
  static const std::array<std::uint32_t, 256> t = [] {
    std::array<std::uint32_t, 256> a{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      a[i] = c;
    }
    return a;
  }();
  return t;
}

template <class T> void put_le(std::uint8_t* p, T v) { std::memcpy(p, &v, sizeof v); }
template <class T> T get_le(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

void put_string(BlobWriter& w, const std::string& s) { w.put(std::vector<char>(s.begin(), s.end())); }

std::string get_string(BlobReader& r, const char* what) {
  std::vector<char> v;
  r.get(v);
  if (v.size() > kMaxString) throw std::runtime_error(std::string(what) + " is implausibly long");
  return std::string(v.begin(), v.end());
}

std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

std::string errno_text() { return std::strerror(errno); }

void write_all(int fd, const std::uint8_t* p, std::size_t n, const fs::path& file) {
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(file.string() + ": write failed: " + errno_text());
    }
    p += k;
    n -= std::size_t(k);
  }
}

void sync_dir(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) throw std::runtime_error(dir.string() + ": cannot open the folder to sync it: " + errno_text());
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw std::runtime_error(dir.string() + ": fsync of the folder failed: " + errno_text());
}

}  // namespace

const char* trayseg_version() { return TRAYSEG_VERSION; }

std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc) {
  const auto& t = crc_table();
  const auto* p = static_cast<const std::uint8_t*>(data);
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = t[(crc ^ p[i]) & 0xffu] ^ (crc >> 8);
  return ~crc;
}

std::vector<std::uint8_t> encode_checkpoint(const Checkpoint& c) {
  BlobWriter w;
  put_string(w, c.program_version);
  put_string(w, c.scenario_source);
  put_string(w, c.scenario_toml);
  put_string(w, c.backend);
  w.put(c.step);
  w.put(c.time);
  const DiscState& d = c.init;
  for (const auto* v : {&d.x, &d.y, &d.vx, &d.vy, &d.diameter}) w.put(*v);
  w.put(d.species);
  w.put(d.fixed);
  w.put(c.backend_state);
  for (const OutputMark* m : {&c.dump, &c.series}) {
    w.put(m->bytes);
    w.put(m->crc);
  }
  w.put(c.wall_time);
  w.put(c.render_wall_time);
  w.put(c.init_wall_time);
  w.put(c.parts);
  w.put(std::uint8_t(c.video ? 1 : 0));
  w.put(std::uint64_t(c.videos.size()));
  for (const VideoPart& v : c.videos) {
    put_string(w, v.file);
    w.put(v.first_step);
    w.put(v.frames);
  }
  const std::vector<std::uint8_t> payload = w.take();

  std::vector<std::uint8_t> out(kHeaderSize + payload.size());
  std::memcpy(out.data(), kMagic, sizeof kMagic);
  put_le<std::uint32_t>(out.data() + 8, kCheckpointFormatVersion);
  put_le<std::uint32_t>(out.data() + 12, 0);
  put_le<std::uint64_t>(out.data() + 16, payload.size());
  put_le<std::uint32_t>(out.data() + 24, crc32(payload.data(), payload.size()));
  put_le<std::uint32_t>(out.data() + 28, crc32(out.data(), 28));
  if (!payload.empty()) std::memcpy(out.data() + kHeaderSize, payload.data(), payload.size());
  return out;
}

Checkpoint decode_checkpoint(const std::vector<std::uint8_t>& b, const std::string& name) {
  auto refuse = [&](const std::string& what) -> CheckpointError {
    return CheckpointError(name + ": " + what);
  };
  if (b.size() < kHeaderSize)
    throw refuse("truncated: " + std::to_string(b.size()) + " bytes, a checkpoint has at least " +
                 std::to_string(kHeaderSize));
  if (std::memcmp(b.data(), kMagic, sizeof kMagic) != 0) throw refuse("not a trayseg checkpoint (wrong magic bytes)");
  const auto version = get_le<std::uint32_t>(b.data() + 8);
  const auto header_crc = get_le<std::uint32_t>(b.data() + 28);
  if (crc32(b.data(), 28) != header_crc) {
    if (version != kCheckpointFormatVersion)
      throw refuse("checkpoint format version " + std::to_string(version) + " (or a damaged header); this trayseg (" +
                   TRAYSEG_VERSION + ") reads version " + std::to_string(kCheckpointFormatVersion));
    throw refuse("corrupt: the header checksum does not match (stored " + hex(header_crc) + ", computed " +
                 hex(crc32(b.data(), 28)) + ")");
  }
  if (version != kCheckpointFormatVersion)
    throw refuse("written in checkpoint format version " + std::to_string(version) + "; this trayseg (" +
                 TRAYSEG_VERSION + ") reads version " + std::to_string(kCheckpointFormatVersion) +
                 " only: resume it with the trayseg that wrote it");
  const auto length = get_le<std::uint64_t>(b.data() + 16);
  const std::uint64_t have = b.size() - kHeaderSize;
  if (length > kMaxPayload) throw refuse("corrupt: implausible payload length " + std::to_string(length));
  if (have < length)
    throw refuse("truncated: the header announces " + std::to_string(length) + " bytes of payload, the file has " +
                 std::to_string(have));
  if (have > length)
    throw refuse("corrupt: " + std::to_string(have - length) + " bytes after the announced end of the payload");
  const auto payload_crc = get_le<std::uint32_t>(b.data() + 24);
  const std::vector<std::uint8_t> payload(b.begin() + kHeaderSize, b.end());
  const std::uint32_t computed = crc32(payload.data(), payload.size());
  if (computed != payload_crc)
    throw refuse("corrupt: the payload checksum does not match (stored " + hex(payload_crc) + ", computed " +
                 hex(computed) + ")");

  Checkpoint c;
  try {
    BlobReader r(payload);
    c.program_version = get_string(r, "the program version");
    c.scenario_source = get_string(r, "the scenario name");
    c.scenario_toml = get_string(r, "the scenario");
    c.backend = get_string(r, "the backend name");
    r.get(c.step);
    r.get(c.time);
    DiscState& d = c.init;
    r.get(d.x);
    const std::size_t n = d.x.size();
    for (auto* v : {&d.y, &d.vx, &d.vy, &d.diameter}) r.get_sized(*v, n);
    r.get_sized(d.species, n);
    r.get_sized(d.fixed, n);
    r.get(c.backend_state);
    for (OutputMark* m : {&c.dump, &c.series}) {
      r.get(m->bytes);
      r.get(m->crc);
    }
    r.get(c.wall_time);
    r.get(c.render_wall_time);
    r.get(c.init_wall_time);
    r.get(c.parts);
    std::uint8_t video = 0;
    r.get(video);
    if (video > 1) throw std::runtime_error("the video flag is " + std::to_string(video));
    c.video = video == 1;
    std::uint64_t nv = 0;
    r.get(nv);
    if (nv > payload.size()) throw std::runtime_error("implausible number of video parts");
    for (std::uint64_t k = 0; k < nv; ++k) {
      VideoPart v;
      v.file = get_string(r, "a video file name");
      r.get(v.first_step);
      r.get(v.frames);
      c.videos.push_back(v);
    }
    r.expect_end();
  } catch (const std::runtime_error& e) {
    // An intact checksum over a payload that does not parse: written by a
    // build with another layout under the same format version.
    throw refuse(std::string("malformed payload (") + e.what() + ")");
  }
  if (c.program_version != TRAYSEG_VERSION)
    throw refuse("written by trayseg " + c.program_version + ", this is trayseg " + TRAYSEG_VERSION +
                 ": the backend state may not match; resume it with the trayseg that wrote it");
  if (c.parts < 1) throw refuse("malformed payload (0 run parts)");
  return c;
}

void sync_file(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY);
  if (fd < 0) throw std::runtime_error(file.string() + ": cannot open to sync: " + errno_text());
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw std::runtime_error(file.string() + ": fsync failed: " + errno_text());
}

void write_checkpoint(const fs::path& dir, const Checkpoint& c) {
  const std::vector<std::uint8_t> bytes = encode_checkpoint(c);
  const fs::path cur = dir / kCheckpointFile, prev = dir / kCheckpointPrevFile;
  const fs::path tmp = dir / (std::string(kCheckpointFile) + ".tmp");
  const fs::path prev_tmp = dir / (std::string(kCheckpointPrevFile) + ".tmp");
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(tmp.string() + ": cannot create: " + errno_text());
  try {
    write_all(fd, bytes.data(), bytes.size(), tmp);
    if (::fsync(fd) != 0) throw std::runtime_error(tmp.string() + ": fsync failed: " + errno_text());
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) throw std::runtime_error(tmp.string() + ": close failed: " + errno_text());
  // Keep the current one as the previous one; checkpoint.bin never goes missing.
  if (fs::exists(cur)) {
    ::unlink(prev_tmp.c_str());
    if (::link(cur.c_str(), prev_tmp.c_str()) == 0) {
      if (::rename(prev_tmp.c_str(), prev.c_str()) != 0)
        throw std::runtime_error(prev.string() + ": rename failed: " + errno_text());
    } else {
      // No hard links on this file system: copy instead.
      std::error_code ec;
      fs::copy_file(cur, prev_tmp, fs::copy_options::overwrite_existing, ec);
      if (ec) throw std::runtime_error(prev_tmp.string() + ": cannot copy the previous checkpoint: " + ec.message());
      sync_file(prev_tmp);
      if (::rename(prev_tmp.c_str(), prev.c_str()) != 0)
        throw std::runtime_error(prev.string() + ": rename failed: " + errno_text());
    }
  }
  if (::rename(tmp.c_str(), cur.c_str()) != 0)
    throw std::runtime_error(cur.string() + ": rename failed: " + errno_text());
  sync_dir(dir);
}

Checkpoint read_checkpoint(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw CheckpointError(file.string() + ": no such checkpoint file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CheckpointError(file.string() + ": cannot open");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw CheckpointError(file.string() + ": read error");
  return decode_checkpoint(bytes, file.string());
}

OutputMark mark_of_prefix(const fs::path& file, std::uint64_t bytes) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  OutputMark m;
  std::vector<char> buf(1 << 20);
  while (m.bytes < bytes) {
    const std::uint64_t want = std::min<std::uint64_t>(buf.size(), bytes - m.bytes);
    in.read(buf.data(), std::streamsize(want));
    const std::uint64_t got = std::uint64_t(in.gcount());
    m.crc = crc32(buf.data(), std::size_t(got), m.crc);
    m.bytes += got;
    if (got < want) break;
  }
  if (m.bytes < bytes)
    throw std::runtime_error(file.string() + ": " + std::to_string(m.bytes) + " bytes, shorter than the " +
                             std::to_string(bytes) + " the checkpoint records");
  return m;
}

}  // namespace trayseg
