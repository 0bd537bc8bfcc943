// Checkpoints of a run (issue 8): everything `trayseg resume DIR` needs to
// continue a run as if it had not stopped.
//
// File layout (little-endian, as written on x86-64):
//
//   offset  size  field
//        0     8  magic "TRAYSGCK"
//        8     4  format version (kCheckpointFormatVersion)
//       12     4  0 (reserved)
//       16     8  payload length (bytes)
//       24     4  CRC-32 of the payload
//       28     4  CRC-32 of bytes 0..27 (the header)
//       32     -  payload (BlobWriter encoding, see checkpoint.cpp)
//
// The magic and the version field stay at these offsets in every format
// version, so a checkpoint of another version is recognised and refused by
// name. CRC-32 is the ISO-HDLC one (zlib's, check value 0xCBF43926 for
// "123456789"): it detects every burst error of up to 32 bits and any
// truncation (the length is in the header).
//
// Writing is atomic: the bytes go to checkpoint.bin.tmp, are fsync'ed, the
// current checkpoint.bin becomes checkpoint.prev.bin (hard link + rename, so
// that checkpoint.bin exists at every instant) and the temporary file is
// renamed to checkpoint.bin; then the folder is fsync'ed.
#pragma once

#include "physics/backend.hpp"

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace trayseg {

constexpr std::uint32_t kCheckpointFormatVersion = 1;
constexpr const char* kCheckpointFile = "checkpoint.bin";
constexpr const char* kCheckpointPrevFile = "checkpoint.prev.bin";

// A refused checkpoint: the message names the file and what is wrong.
struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The trayseg version checkpoints are written with and must carry to be read.
const char* trayseg_version();

// CRC-32 (ISO-HDLC) of n bytes, continuing from `crc` (0 to start).
std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc = 0);

// A prefix of an output file as the run wrote it.
struct OutputMark {
  std::uint64_t bytes = 0;  // length (bytes)
  std::uint32_t crc = 0;    // CRC-32 of those bytes
};

// One video file of the run: the first run writes video.mp4, each resumed
// part video_part<k>.mp4.
struct VideoPart {
  std::string file;              // name inside the run folder
  std::uint64_t first_step = 0;  // step of the state the part continues from
  std::uint64_t frames = 0;      // frames written into it up to this checkpoint
};

struct Checkpoint {
  std::string program_version;  // trayseg version that wrote it
  std::string scenario_source;  // the scenario file the run started from
  std::string scenario_toml;    // the resolved scenario, = DIR/scenario.toml
  std::string backend;          // Backend::name()
  std::uint64_t step = 0;       // model steps done
  double time = 0;              // simulated time (s)
  DiscState init;               // the state the backend was created from
  std::vector<std::uint8_t> backend_state;  // Backend::save()
  OutputMark dump, series;      // dump.lammpstrj and series.csv at `step`
  double wall_time = 0;         // wall time of the run loop so far, all parts (s)
  double render_wall_time = 0;  // of it, rendering and encoding (s)
  double init_wall_time = 0;    // building the initial state, first part (s)
  std::uint32_t parts = 1;      // run parts so far: 1 + the number of resumes
  bool video = true;            // the run writes video and snapshots
  std::vector<VideoPart> videos;
};

// The file's bytes; decode(encode(c)) == c.
std::vector<std::uint8_t> encode_checkpoint(const Checkpoint& c);
// Throws CheckpointError naming `name` (the file) on anything that is not an
// intact checkpoint of this format version and program version.
Checkpoint decode_checkpoint(const std::vector<std::uint8_t>& bytes, const std::string& name);

// Atomic write into DIR (see the top of this file); throws std::runtime_error
// on an I/O error.
void write_checkpoint(const std::filesystem::path& dir, const Checkpoint& c);
// Reads and decodes one file; throws CheckpointError.
Checkpoint read_checkpoint(const std::filesystem::path& file);

// Flushes a file's data to the disk (fsync); throws std::runtime_error.
void sync_file(const std::filesystem::path& file);

// The mark of a file's first `bytes` bytes as it is now on disk; throws
// std::runtime_error when the file is shorter.
OutputMark mark_of_prefix(const std::filesystem::path& file, std::uint64_t bytes);

}  // namespace trayseg
