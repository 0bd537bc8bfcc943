// Checkpoints (issue 8), in process: the file format and its refusals, the
// atomic write, the Box2D backend's save/restore (what it restores exactly
// and what differs), and the failure guard.
#include "physics/box2d/box2d_backend.hpp"
#include "app/io/checkpoint.hpp"
#include "app/driver/guard.hpp"
#include "tests/helpers.hpp"
#include "app/setup/initial_state.hpp"
#include "app/driver/backend_factory.hpp"
#include "app/driver/run.hpp"
#include "app/driver/run_observers.hpp"
#include "app/io/output_folder.hpp"
#include "app/io/summary.hpp"
#include "app/setup/initial_state.hpp"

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
  const fs::path dir = fs::temp_directory_path() / "trayseg_checkpoint_atomic";
  fs::remove_all(dir);
  fs::create_directories(dir);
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
  const fs::path f = fs::temp_directory_path() / "trayseg_checkpoint_mark.txt";
  std::ofstream(f, std::ios::binary) << "123456789 and more";
  const OutputMark m = mark_of_prefix(f, 9);
  EXPECT_EQ(m.bytes, 9u);
  EXPECT_EQ(m.crc, 0xCBF43926u);
  EXPECT_THROW(mark_of_prefix(f, 1000), std::runtime_error);
  fs::remove(f);
}

// ---- Box2D save/restore.

Scenario box2d_scenario(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = {"run.backend=box2d"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", sets);
}

double max_distance(const DiscState& a, const DiscState& b, double Lx) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    double dx = a.x[i] - b.x[i];
    dx -= Lx * std::round(dx / Lx);
    worst = std::max(worst, std::hypot(dx, a.y[i] - b.y[i]));
  }
  return worst;
}

// Everything save() holds comes back bit for bit: positions (double and
// float), velocities, step, accumulators (diagnostics), counters (stats).
TEST(Box2DCheckpoint, RestoreReproducesTheSavedStateExactly) {
  const Scenario s = box2d_scenario();
  const DiscState init = build_initial_state(s);
  auto a = make_backend(s, init, 1);
  a->set_fixed(5, true);
  a->advance(300);
  (void)a->take_diagnostics();
  a->advance(157);
  const std::vector<std::uint8_t> blob = a->save();
  auto b = make_backend(s, init, 1);
  b->set_fixed(5, true);
  b->restore(blob);
  EXPECT_EQ(b->step_count(), 457u);
  DiscState sa, sb;
  a->read_state(sa);
  b->read_state(sb);
  EXPECT_EQ(state_hash(sa), state_hash(sb));
  EXPECT_EQ(sa.fixed, sb.fixed);
  EXPECT_EQ(b->save(), blob);  // the float positions and velocities, ghosts, counters too
  const Box2DStats ta = box2d_stats(*a), tb = box2d_stats(*b);
  EXPECT_EQ(ta.wraps, tb.wraps);
  EXPECT_EQ(ta.ghosts, tb.ghosts);
  EXPECT_EQ(ta.resyncs, tb.resyncs);
  EXPECT_GT(ta.ghosts, 0u);
  const Diagnostics da = a->take_diagnostics(), db = b->take_diagnostics();
  EXPECT_EQ(da.elapsed, db.elapsed);
  EXPECT_EQ(da.wall_force_bottom, db.wall_force_bottom);
  EXPECT_EQ(da.wall_force_top, db.wall_force_top);
  EXPECT_EQ(da.fixed_force_x, db.fixed_force_x);
  EXPECT_EQ(da.max_overlap, db.max_overlap);
  EXPECT_GT(da.wall_force_bottom + da.wall_force_top, 0.0);
}

// Restoring is a function of the blob alone: into a fresh backend or into
// one that has run on, the continuation has the same bits.
TEST(Box2DCheckpoint, RestoreDoesNotDependOnTheRestoringBackend) {
  const Scenario s = box2d_scenario();
  const DiscState init = build_initial_state(s);
  auto a = make_backend(s, init, 1);
  a->advance(400);
  const std::vector<std::uint8_t> blob = a->save();
  auto fresh = make_backend(s, init, 1), used = make_backend(s, init, 1);
  used->advance(250);
  fresh->restore(blob);
  used->restore(blob);
  fresh->advance(600);
  used->advance(600);
  DiscState x, y;
  fresh->read_state(x);
  used->read_state(y);
  EXPECT_EQ(state_hash(x), state_hash(y));
}

// Free discs (drive and noise, no contacts; some cross the seam, so ghosts
// and wraps are restored too): the continuation is bit-identical.
TEST(Box2DCheckpoint, DiscsWithoutContactsContinueBitIdentically) {
  Model m = paper_model(1e-3, true, true);
  DiscState d;
  for (int k = 0; k < 40; ++k)  // 2 cm apart along x, rows 4 cm apart: no contacts in 3 s
    add_disc(d, k % 2, k % 2 ? 0.7 : 1.0, 0.5 + 2.0 * (k % 20) - (k < 20 ? 0.0 : 0.9), 6.0 + 8.0 * (k / 20),
             k % 2 ? 3.0 : -2.0, 0.0);
  auto whole = make_box2d_backend(m, d, {});
  whole->advance(1500);
  const std::vector<std::uint8_t> blob = whole->save();
  whole->advance(1500);
  auto resumed = make_box2d_backend(m, d, {});
  resumed->restore(blob);
  resumed->advance(1500);
  DiscState a, b;
  whole->read_state(a);
  resumed->read_state(b);
  const Box2DStats st = box2d_stats(*whole);
  std::printf("measured: free discs, box2d: wraps %llu, contacts %llu, max |dr| after restore %.3g cm\n",
              static_cast<unsigned long long>(st.wraps), static_cast<unsigned long long>(st.contacts),
              max_distance(a, b, m.Lx));
  EXPECT_GT(st.wraps, 0u);
  EXPECT_EQ(state_hash(a), state_hash(b));
}

// A dense state (stripes, (0.34, 0.30), dt 1e-3): the continuation departs
// from the uninterrupted run, starting at float rounding (the solver visits
// the contacts in another order), then grows as chaos does; the temperatures
// of the two runs over steps 1000-3000 after the restore are printed for
// comparison.
TEST(Box2DCheckpoint, DenseStateDepartsByRoundingOnly) {
  const Scenario s = box2d_scenario();
  const DiscState init = build_initial_state(s);
  const Model m = s.model();
  auto whole = make_backend(s, init, 1);
  whole->advance(1000);
  const std::vector<std::uint8_t> blob = whole->save();
  auto resumed = make_backend(s, init, 1);
  resumed->restore(blob);
  double first = 0;
  EnergyMoments ew, er;
  std::printf("measured: box2d dense continuation, max |dr| (cm) after n steps:");
  for (int k = 1; k <= 3000; ++k) {
    whole->advance(1);
    resumed->advance(1);
    DiscState a, b;
    whole->read_state(a);
    resumed->read_state(b);
    const double dr = max_distance(a, b, m.Lx);
    if (k == 1) first = dr;
    if (k == 1 || k == 10 || k == 100 || k == 1000 || k == 3000) std::printf(" %d: %.3g", k, dr);
    if (k > 1000 && k % 10 == 0) {
      ew.add(a, m);
      er.add(b, m);
    }
  }
  std::printf("\n");
  std::printf("measured: box2d dense continuation, kT_big %.4f vs %.4f, kT_small %.4f vs %.4f erg (steps 1000-3000)\n",
              ew.mean(0), er.mean(0), ew.mean(1), er.mean(1));
  // One step after the restore, the difference is float rounding of a few
  // contacts: far below the overlap Box2D leaves (b2_linearSlop 0.005 cm),
  // but not zero (the contact cache is not restored).
  EXPECT_GT(first, 0.0);
  EXPECT_LT(first, 1e-4);
}

TEST(Box2DCheckpoint, RefusesABlobThatDoesNotFit) {
  const Scenario s = box2d_scenario();
  const DiscState init = build_initial_state(s);
  auto b = make_backend(s, init, 1);
  b->advance(10);
  std::vector<std::uint8_t> blob = b->save();
  const DiscState before = [&] { DiscState x; b->read_state(x); return x; }();
  std::vector<std::uint8_t> cut(blob.begin(), blob.begin() + std::ptrdiff_t(blob.size() / 2));
  EXPECT_THROW(b->restore(cut), std::runtime_error);
  DiscState fewer = init;
  fewer.resize(init.size() - 1);
  auto c = make_backend(s, fewer, 1);
  EXPECT_THROW(c->restore(blob), std::runtime_error);
  // Other settings (here substeps) or another backend's blob.
  auto d = make_backend(box2d_scenario({"box2d.substeps=2"}), init, 1);
  EXPECT_THROW(d->restore(blob), std::runtime_error);
  auto ref = make_backend(load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {}), init, 1);
  EXPECT_THROW(b->restore(ref->save()), std::runtime_error);
  EXPECT_THROW(ref->restore(blob), std::runtime_error);
  // A refused blob leaves the backend as it was.
  DiscState after;
  b->read_state(after);
  EXPECT_EQ(state_hash(before), state_hash(after));
  EXPECT_EQ(b->step_count(), 10u);
}

// ---- The failure guard.

DiscState two_discs(const Model& m) {
  DiscState d;
  add_disc(d, 0, 1.0, 10.0, 10.0, 1.0, 0.0);
  add_disc(d, 1, 0.7, 20.0, 5.0, 0.0, 1.0);
  (void)m;
  return d;
}

TEST(Guard, AcceptsAHealthyState) {
  const Model m = paper_model(6e-6, true, true);
  const DiscState d = two_discs(m);
  EXPECT_FALSE(check_state(d, m, "reference", GuardLimits{}).has_value());
  EXPECT_FALSE(check_overlap(d, m, "reference", 0.01, GuardLimits{}).has_value());
}

TEST(Guard, NamesTheDiscThatIsNotFinite) {
  const Model m = paper_model(6e-6, true, true);
  DiscState d = two_discs(m);
  d.vy[1] = std::numeric_limits<double>::quiet_NaN();
  const auto t = check_state(d, m, "reference", GuardLimits{});
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->disc, 1u);
  EXPECT_NE(t->what.find("vy = nan"), std::string::npos) << t->what;
  const std::string msg = describe(*t, d, 1234, 0.5, "reference");
  for (const char* w : {"disc 1 ", "dump id 2", "small", "step 1234", "backend reference", "likely cause"})
    EXPECT_NE(msg.find(w), std::string::npos) << msg;
  std::printf("measured: guard message: %s\n", msg.c_str());
}

TEST(Guard, DiscBeyondAWall) {
  const Model m = paper_model(1e-3, true, true);
  DiscState d = two_discs(m);
  d.y[0] = m.Ly + 0.2;
  const auto t = check_state(d, m, "box2d", GuardLimits{});
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->disc, 0u);
  EXPECT_NE(t->what.find("beyond the wall y = 20"), std::string::npos) << t->what;
  EXPECT_NE(t->cause.find("box2d.dt"), std::string::npos) << t->cause;
  d.y[0] = -0.01;
  EXPECT_TRUE(check_state(d, m, "box2d", GuardLimits{}).has_value());
  d.y[0] = 5;
  d.x[0] = m.Lx;  // not wrapped: a backend defect
  const auto u = check_state(d, m, "box2d", GuardLimits{});
  ASSERT_TRUE(u.has_value());
  EXPECT_NE(u->what.find("outside [0, Lx"), std::string::npos) << u->what;
}

TEST(Guard, OverlapAboveTheBoundFindsThePair) {
  const Model m = paper_model(6e-6, true, true);
  DiscState d = two_discs(m);
  add_disc(d, 1, 0.7, 20.3, 5.0, 0.0, -1.0);  // overlaps disc 1 by 0.4 cm = 0.57 D
  const auto t = check_overlap(d, m, "reference", 0.57, GuardLimits{});
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->disc, 1u);
  EXPECT_NE(t->what.find("overlaps disc 2"), std::string::npos) << t->what;
  EXPECT_NE(t->cause.find("contact.kn"), std::string::npos) << t->cause;  // dt is fine: soft contacts
  // Under the bound, or with a compressed start allowed more: no trip.
  EXPECT_FALSE(check_overlap(d, m, "reference", 0.49, GuardLimits{}).has_value());
  EXPECT_EQ(guard_limits(0.05).max_overlap, 0.5);
  EXPECT_EQ(guard_limits(0.4).max_overlap, 0.8);
  EXPECT_FALSE(check_overlap(d, m, "reference", 0.57, guard_limits(0.4)).has_value());
  // A coarse dt is named as the cause.
  const Model coarse = paper_model(2e-4, true, true);
  const auto c = check_overlap(d, coarse, "reference", 0.57, GuardLimits{});
  ASSERT_TRUE(c.has_value());
  EXPECT_NE(c->cause.find("dt too large for this density: run.dt = 0.0002"), std::string::npos) << c->cause;
  // Across the seam too (minimum image in x).
  DiscState e;
  add_disc(e, 0, 1.0, 0.2, 10.0, 0, 0);
  add_disc(e, 0, 1.0, 39.6, 10.0, 0, 0);  // 0.6 cm apart through the seam: overlap 0.4 D
  add_disc(e, 0, 1.0, 20.0, 10.0, 0, 0);
  const auto f = check_overlap(e, m, "reference", 0.9, GuardLimits{});
  ASSERT_TRUE(f.has_value());
  EXPECT_NE(f->what.find("by 0.4 "), std::string::npos) << f->what;
}

}  // namespace
}  // namespace trayseg::test
