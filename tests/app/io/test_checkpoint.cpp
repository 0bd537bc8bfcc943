// Checkpoints (issue 8), in process: the file format and its refusals and
// the atomic write. The Box2D backend's save/restore is tested in
// tests/physics/box2d/test_box2d_checkpoint.cpp, the failure guard in
// tests/app/driver/test_guard.cpp.
#include "app/io/checkpoint.hpp"
#include "tests/helpers.hpp"
#include "app/io/output_folder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

namespace trayseg::test {
namespace {

namespace fs = std::filesystem;

// ---- CRC-32 and the file format.

TEST(Checkpoint, Crc32IsTheIsoHdlcOne) {
  const char* s = "123456789";
  EXPECT_EQ(crc32(s, 9), 0xCBF43926u);  // the standard check value
  // Incremental = in one go.
  EXPECT_EQ(crc32(s + 4, 5, crc32(s, 4)), 0xCBF43926u);
  EXPECT_EQ(crc32(s, 0), 0u);
}

Checkpoint sample_checkpoint() {
  Checkpoint c;
  c.program_version = trayseg_version();
  c.scenario_source = "scenarios/stripes.toml";
  c.scenario_toml = "[run]\nduration = 1.0\n";
  c.backend = "reference";
  c.step = 123456;
  c.time = 0.740736;
  add_disc(c.init, 0, 1.0, 3.0, 4.0, 0.5, -0.25);
  add_disc(c.init, 1, 0.7, 30.0, 14.0, -1.5, 2.0);
  c.init.fixed[1] = 1;
  c.backend_state = {1, 2, 3, 250, 0, 7};
  c.dump = {98765, 0xdeadbeefu};
  c.series = {4321, 0x01234567u};
  c.wall_time = 12.5;
  c.render_wall_time = 0.25;
  c.init_wall_time = 0.5;
  c.parts = 2;
  c.video = true;
  c.videos = {{"video.mp4", 0, 40}, {"video_part2.mp4", 100000, 3}};
  return c;
}

TEST(Checkpoint, EncodeDecodeRoundTrip) {
  const Checkpoint c = sample_checkpoint();
  EXPECT_FALSE(c.program_version.empty());
  const Checkpoint d = decode_checkpoint(encode_checkpoint(c), "test");
  EXPECT_EQ(d.program_version, c.program_version);
  EXPECT_EQ(d.scenario_source, c.scenario_source);
  EXPECT_EQ(d.scenario_toml, c.scenario_toml);
  EXPECT_EQ(d.backend, c.backend);
  EXPECT_EQ(d.step, c.step);
  EXPECT_EQ(d.time, c.time);
  EXPECT_EQ(state_hash(d.init), state_hash(c.init));
  EXPECT_EQ(d.init.fixed, c.init.fixed);
  EXPECT_EQ(d.init.diameter, c.init.diameter);
  EXPECT_EQ(d.backend_state, c.backend_state);
  EXPECT_EQ(d.dump.bytes, c.dump.bytes);
  EXPECT_EQ(d.dump.crc, c.dump.crc);
  EXPECT_EQ(d.series.bytes, c.series.bytes);
  EXPECT_EQ(d.series.crc, c.series.crc);
  EXPECT_EQ(d.wall_time, c.wall_time);
  EXPECT_EQ(d.render_wall_time, c.render_wall_time);
  EXPECT_EQ(d.init_wall_time, c.init_wall_time);
  EXPECT_EQ(d.parts, c.parts);
  EXPECT_EQ(d.video, c.video);
  ASSERT_EQ(d.videos.size(), 2u);
  EXPECT_EQ(d.videos[1].file, "video_part2.mp4");
  EXPECT_EQ(d.videos[1].first_step, 100000u);
  EXPECT_EQ(d.videos[1].frames, 3u);
}

// A damaged file, each refused with a message that says what is wrong.
struct Damage {
  std::string name;
  std::function<void(std::vector<std::uint8_t>&)> apply;
  std::string must_mention;
};

void PrintTo(const Damage& d, std::ostream* os) { *os << d.name; }

void set_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) { std::memcpy(b.data() + at, &v, 4); }
void fix_header_crc(std::vector<std::uint8_t>& b) { set_u32(b, 28, crc32(b.data(), 28)); }

class CheckpointDamage : public ::testing::TestWithParam<Damage> {};

TEST_P(CheckpointDamage, IsRefusedWithAClearMessage) {
  std::vector<std::uint8_t> b = encode_checkpoint(sample_checkpoint());
  GetParam().apply(b);
  try {
    decode_checkpoint(b, "run/checkpoint.bin");
    FAIL() << "accepted";
  } catch (const CheckpointError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("run/checkpoint.bin: ", 0), 0u) << msg;
    EXPECT_NE(msg.find(GetParam().must_mention), std::string::npos) << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CheckpointDamage,
    ::testing::Values(
        Damage{"Empty", [](auto& b) { b.clear(); }, "truncated: 0 bytes"},
        Damage{"HeaderOnlyHalf", [](auto& b) { b.resize(20); }, "truncated: 20 bytes"},
        Damage{"HeaderWithoutPayload", [](auto& b) { b.resize(32); }, "truncated: the header announces"},
        Damage{"HalfPayload", [](auto& b) { b.resize(32 + (b.size() - 32) / 2); }, "truncated"},
        Damage{"LastByteMissing", [](auto& b) { b.pop_back(); }, "truncated"},
        Damage{"TrailingBytes", [](auto& b) { b.push_back(0); }, "1 bytes after the announced end"},
        Damage{"FlippedPayloadBit", [](auto& b) { b[b.size() / 2] ^= 0x10; }, "payload checksum does not match"},
        Damage{"FlippedLastByte", [](auto& b) { b.back() ^= 0xff; }, "payload checksum does not match"},
        Damage{"FlippedLengthBit", [](auto& b) { b[17] ^= 0x01; }, "header checksum does not match"},
        Damage{"WrongMagic", [](auto& b) { b[0] = 'X'; }, "not a trayseg checkpoint"},
        Damage{"TextFile", [](auto& b) { const std::string t = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n"; b.assign(t.begin(), t.end()); }, "not a trayseg checkpoint"},
        Damage{"NewerFormatVersion", [](auto& b) { set_u32(b, 8, 2); fix_header_crc(b); }, "checkpoint format version 2"},
        Damage{"NewerVersionDamagedHeader", [](auto& b) { set_u32(b, 8, 7); }, "format version 7"},
        Damage{"OtherProgramVersion",
               [](auto& b) {
                 Checkpoint c = sample_checkpoint();
                 c.program_version = "0.0.1-old";
                 b = encode_checkpoint(c);
               },
               "written by trayseg 0.0.1-old"},
        // A payload whose checksum is right but whose layout is not (another
        // build under the same format version).
        Damage{"MalformedPayload",
               [](auto& b) {
                 b.resize(32 + 5);
                 std::memset(b.data() + 32, 0xff, 5);
                 const std::uint64_t len = 5;
                 std::memcpy(b.data() + 16, &len, 8);
                 set_u32(b, 24, crc32(b.data() + 32, 5));
                 fix_header_crc(b);
               },
               "malformed payload"}),
    [](const ::testing::TestParamInfo<Damage>& i) { return i.param.name; });

TEST(Checkpoint, AtomicWriteKeepsThePreviousOne) {
  const fs::path dir = empty_dir("checkpoint_atomic");
  Checkpoint a = sample_checkpoint(), b = sample_checkpoint();
  a.step = 100;
  b.step = 200;
  write_checkpoint(dir, a);
  EXPECT_EQ(read_checkpoint(dir / kCheckpointFile).step, 100u);
  EXPECT_FALSE(fs::exists(dir / kCheckpointPrevFile));
  write_checkpoint(dir, b);
  EXPECT_EQ(read_checkpoint(dir / kCheckpointFile).step, 200u);
  EXPECT_EQ(read_checkpoint(dir / kCheckpointPrevFile).step, 100u);
  b.step = 300;
  write_checkpoint(dir, b);
  EXPECT_EQ(read_checkpoint(dir / kCheckpointFile).step, 300u);
  EXPECT_EQ(read_checkpoint(dir / kCheckpointPrevFile).step, 200u);
  // No temporary file is left behind.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(e.path().extension(), ".bin") << e.path();
  }
  EXPECT_EQ(files, 2);
  EXPECT_THROW(read_checkpoint(dir / "missing.bin"), CheckpointError);
  fs::remove_all(dir);
}

TEST(Checkpoint, MarkOfPrefix) {
  const fs::path f = temp_path("checkpoint_mark.txt");
  std::ofstream(f, std::ios::binary) << "123456789 and more";
  const OutputMark m = mark_of_prefix(f, 9);
  EXPECT_EQ(m.bytes, 9u);
  EXPECT_EQ(m.crc, 0xCBF43926u);
  EXPECT_THROW(mark_of_prefix(f, 1000), std::runtime_error);
  fs::remove(f);
}

}  // namespace
}  // namespace trayseg::test
