// The dump file (app/io/dump.hpp): trayseg's frames read back exactly; the
// reader takes LAMMPS's own dumps and refuses what is not a tray state, with
// the file, the line and the column.
#include "app/io/dump.hpp"
#include "tests/helpers.hpp"
#include "tests/app/studies/lammps_support.hpp"
#include "app/setup/initial_state.hpp"
#include "app/io/scenario.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace trayseg::test {
namespace {

namespace fs = std::filesystem;

// A scenario at area fractions phis, phib (of the small and big discs).
Scenario scene(double phis, double phib) {
  return parse_scenario("[species.big]\narea_fraction = " + std::to_string(phib) +
                            "\n[species.small]\narea_fraction = " + std::to_string(phis) + "\n",
                        "test.toml", {});
}

TEST(Dump, WriteThenReadIsExact) {
  const Scenario s = scene(0.10, 0.10);
  const DiscState a = build_initial_state(s);
  std::ostringstream os;
  write_dump_frame(os, 1.5, 250000, s.Lx, s.Ly, a);
  write_dump_frame(os, 3.0, 500000, s.Lx, s.Ly, a);
  const std::string path = ::testing::TempDir() + "/trayseg_dump_test.lammpstrj";
  { std::ofstream(path) << os.str(); }
  const auto frames = read_dump(path);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[1].step, 500000u);
  EXPECT_EQ(frames[1].time, 3.0);
  EXPECT_EQ(frames[1].Lx, s.Lx);
  EXPECT_EQ(state_hash(frames[1].discs), state_hash(a));
  EXPECT_EQ(frames[1].discs.diameter, a.diameter);
  EXPECT_EQ(frames[1].discs.species, a.species);
}

// read_dump's refusal of a file holding `text` ("" = read without one).
std::string dump_refusal(const std::string& path, const std::string& text) {
  { std::ofstream(path) << text; }
  try {
    read_dump(path);
  } catch (const std::runtime_error& e) {
    return std::string(e.what());
  }
  return std::string();
}

// Dumps that are not tray states are refused with the file and line: x not
// periodic (its positions would come back wrapped), and bounds lines that are
// not exactly "lo hi" (fuzz_dump found both: "pp\x9dff" and "0 4g0").
TEST(Dump, RefusesBoxesThatAreNotATray) {
  const std::string head = "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n1\n";
  const std::string atoms = "ITEM: ATOMS id type radius x y vx vy\n1 1 0.5 35 5 0 0\n";
  const std::string path = ::testing::TempDir() + "/trayseg_dump_box.lammpstrj";
  auto refusal = [&](const std::string& box) { return dump_refusal(path, head + box + atoms); };
  EXPECT_EQ(refusal("ITEM: BOX BOUNDS pp ff pp\n0 40\n0 20\n-0.5 0.5\n"), "");
  EXPECT_EQ(refusal("ITEM: BOX BOUNDS ff ff pp\n0 40\n0 20\n-0.5 0.5\n"),
            path + ":5: x boundary is 'ff'; a tray is periodic in x (pp)");
  EXPECT_EQ(refusal("ITEM: BOX BOUNDS pp ff pp\n0 4g0\n0 20\n-0.5 0.5\n"),
            path + ":6: expected two finite numbers lo < hi for the x bounds, got '0 4g0'");
  EXPECT_EQ(refusal("ITEM: BOX BOUNDS pp ff pp\n0 40\n0\n-0.5 0.5\n"),
            path + ":7: expected two finite numbers lo < hi for the y bounds, got '0'");
  EXPECT_EQ(refusal("ITEM: BOX BOUNDS pp ff pp\n0 40\n-1e308 1e308\n-0.5 0.5\n"),
            path + ":7: expected two finite numbers lo < hi for the y bounds, got '-1e308 1e308'");
}

// Atom lines are read token by token: a non-number and a NaN or infinite
// position or velocity are refused by column name, with the file and line.
TEST(Dump, RefusesAtomLinesByColumn) {
  const std::string head = "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp ff pp\n0 40\n0 20\n-0.5 0.5\n"
                           "ITEM: ATOMS id type radius x y vx vy\n";
  const std::string path = ::testing::TempDir() + "/trayseg_dump_atoms.lammpstrj";
  auto refusal = [&](const std::string& atom) { return dump_refusal(path, head + atom); };
  EXPECT_EQ(refusal("1 1 0.5 35 5 0 0\n"), "");
  EXPECT_EQ(refusal("1 1 0.5 35 5 1e-320 0\n"), "");  // a subnormal speed is a speed
  EXPECT_EQ(refusal("1 1 0.5 35 5 1e999 0\n"), path + ":10: vx = inf: positions and velocities must be finite");
  EXPECT_EQ(refusal("1 1 0.5 nan 5 0 0\n"), path + ":10: x = nan: positions and velocities must be finite");
  EXPECT_EQ(refusal("1 1 0.5 35 5 0 -inf\n"), path + ":10: vy = -inf: positions and velocities must be finite");
  EXPECT_EQ(refusal("1 1 0.5 35 five 0 0\n"), path + ":10: y must be a number, got 'five'");
  EXPECT_EQ(refusal("1 1 0.5 35 5 0\n"), path + ":10: expected 7 numbers (1 1 0.5 35 5 0)");
  // A control character quoted from the input shows as '?': a NUL in a
  // column name (fuzz_dump found it) must not cut the message short.
  std::string nul_head = head;
  nul_head.replace(nul_head.find(" vx "), 4, std::string(" v\0x ", 5));
  EXPECT_EQ(dump_refusal(path, nul_head + "1 1 0.5 35 5 five 0\n"), path + ":10: v?x must be a number, got 'five'");
}

// The dump reader takes LAMMPS's own dumps: ITEM: UNITS (cgs only), columns
// in any order, a box not at the origin, x outside the periodic box
// (LAMMPS wraps only at re-neighbouring); trayseg's own frames read back
// bit for bit and write out the same bytes.
TEST(LammpsDump, ReadsLammpsDumpsAndKeepsTrayseg) {
  const fs::path dir = empty_dir("lammps_dump");
  write_text(dir / "l.lammpstrj",
             "ITEM: UNITS\ncgs\nITEM: TIME\n0.25\nITEM: TIMESTEP\n41667\nITEM: NUMBER OF ATOMS\n2\n"
             "ITEM: BOX BOUNDS pp ff pp\n-20 20\n-10 10\n-0.5 0.5\n"
             "ITEM: ATOMS vy vx y x radius type id\n"
             "0.5 1.5 -9.5 20.25 0.35 2 2\n-1 2 0 -19 0.5 1 1\n");
  const auto f = read_dump((dir / "l.lammpstrj").string());
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].time, 0.25);
  EXPECT_EQ(f[0].step, 41667u);
  EXPECT_EQ(f[0].Lx, 40.0);
  EXPECT_EQ(f[0].Ly, 20.0);
  const DiscState& d = f[0].discs;
  EXPECT_EQ(d.species[0], 0);
  EXPECT_EQ(d.species[1], 1);
  EXPECT_DOUBLE_EQ(d.x[0], 1.0);    // -19 - (-20)
  EXPECT_DOUBLE_EQ(d.x[1], 0.25);   // 20.25 + 20 = 40.25, wrapped
  EXPECT_DOUBLE_EQ(d.y[1], 0.5);
  EXPECT_EQ(d.vx[1], 1.5);
  EXPECT_EQ(d.vy[0], -1.0);
  EXPECT_EQ(d.diameter[1], 0.7);
  write_text(dir / "lj.lammpstrj", "ITEM: UNITS\nlj\n");
  EXPECT_THROW(read_dump((dir / "lj.lammpstrj").string()), std::runtime_error);

  // trayseg's own dump: read back exactly, written again byte for byte.
  const Scenario s = load_scenario(kStripes, {"species.big.count=20", "species.small.count=30"});
  const DiscState init = build_initial_state(s);
  std::ostringstream a;
  write_dump_frame(a, 1.5, 250000, s.Lx, s.Ly, init);
  write_text(dir / "t.lammpstrj", a.str());
  const auto g = read_dump((dir / "t.lammpstrj").string());
  ASSERT_EQ(g.size(), 1u);
  std::ostringstream b;
  write_dump_frame(b, g[0].time, g[0].step, g[0].Lx, g[0].Ly, g[0].discs);
  EXPECT_EQ(a.str(), b.str());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace trayseg::test
