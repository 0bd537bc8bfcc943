// What a scenario costs, checked before any work: a scene that does not fit
// this machine's memory is refused (exit 2, nothing written), long packings
// and runs are announced, and the estimate bounds what a real packing and
// backend take.
#include "app/driver/backend_factory.hpp"
#include "app/driver/simulation.hpp"
#include "app/io/output_folder.hpp"
#include "app/io/scenario.hpp"
#include "app/setup/initial_state.hpp"
#include "app/setup/resources.hpp"
#include "tests/helpers.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

namespace trayseg {
namespace {

using test::kStripes;

ResourceOptions with_memory(double bytes, int threads = 1) {
  ResourceOptions o;
  o.mem_available = bytes;
  o.threads = threads;
  return o;
}

TEST(Resources, StripesSceneFitsAndItsRunIsAnnounced) {
  const Scenario s = load_scenario(kStripes, {});
  std::vector<std::string> notes, warnings;
  const ResourceEstimate e = check_resources(s, with_memory(1e9), &notes, &warnings);
  EXPECT_NEAR(e.discs, 993, 1);
  EXPECT_NEAR(e.steps, 100 / 6e-6, 1);
  EXPECT_LT(e.bytes, 1e9);
  EXPECT_LT(e.pack_seconds, 60);
  EXPECT_GT(e.run_seconds, 60);  // 1.7e7 steps of 993 discs
  ASSERT_EQ(notes.size(), 1u);  // the run's, not the packing's
  EXPECT_NE(notes[0].find("the run"), std::string::npos) << notes[0];
  EXPECT_TRUE(warnings.empty());
  // More threads shorten the reference's run; Box2D needs more memory.
  EXPECT_LT(estimate_resources(s, with_memory(1e9, 2)).run_seconds, e.run_seconds);
  ResourceOptions both = with_memory(1e9);
  both.backends = {"reference", "box2d"};
  EXPECT_GT(estimate_resources(s, both).bytes, e.bytes);
  ResourceOptions build_only = with_memory(1e9);
  build_only.runs = false;
  EXPECT_EQ(estimate_resources(s, build_only).run_seconds, 0.0);
}

// 4000 x 2000 cm is about 1e7 discs: refused where they do not fit, else
// announced (packing and run) and warned about (more than a day).
TEST(Resources, HugeTrayIsRefusedOrAnnounced) {
  const Scenario s = load_scenario(kStripes, {"tray.Lx=4000", "tray.Ly=2000"});
  try {
    check_resources(s, with_memory(2e9));
    FAIL() << "1e7 discs fitted in 2 GB";
  } catch (const ScenarioCombinationError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(short_number(estimate_resources(s).discs) + " discs"), std::string::npos) << msg;
    EXPECT_NE(msg.find("9.9"), std::string::npos) << msg;  // 9.9e6
    EXPECT_NE(msg.find(" bytes ("), std::string::npos) << msg;
  }
  std::vector<std::string> notes, warnings;
  const ResourceEstimate e = check_resources(s, with_memory(1e12), &notes, &warnings);
  EXPECT_GT(e.bytes, 2e9);
  EXPECT_GT(e.pack_seconds, 600);
  EXPECT_GT(e.run_seconds, 86400);
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_NE(notes[0].find("packing"), std::string::npos) << notes[0];
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("above a day"), std::string::npos) << warnings[0];
}

// The command: 1e11 discs ended in std::bad_alloc (exit 134); it is
// now refused at once, before any folder is made.
TEST(Resources, TrayOfAHundredBillionDiscsIsRefusedAtOnce) {
  namespace fs = std::filesystem;
  const fs::path out = test::fresh_dir("resources_huge");
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(test::run_trayseg("run " + kStripes + " --set tray.Lx=400000 --set tray.Ly=200000 --out " + out.string()), 2);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30);
  EXPECT_FALSE(fs::exists(out));
  try {
    load_for_output(kStripes, {"tray.Lx=400000", "tray.Ly=200000"}, out, false);
    FAIL() << "1e11 discs were accepted";
  } catch (const ScenarioCombinationError& e) {
    EXPECT_NE(std::string(e.what()).find("9.925e10 discs on the 400000 x 200000 cm tray need about "), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
}

// A dump's disc count comes from its header, but never more than the file
// can hold (a header announcing 99999999 atoms in a few bytes).
TEST(Resources, DumpStartCountsTheDumpsDiscs) {
  namespace fs = std::filesystem;
  const fs::path dir = test::empty_dir("resources_dump");
  const std::string head = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n";
  const std::string rest = "\nITEM: BOX BOUNDS pp ff pp\n0 40\n0 20\n-0.5 0.5\nITEM: ATOMS id type radius x y vx vy\n"
                           "1 1 0.5 3 4 0 0\n2 2 0.35 8 4 0 0\n";
  std::ofstream(dir / "two.lammpstrj") << head << "2" << rest;
  std::ofstream(dir / "liar.lammpstrj") << head << "99999999" << rest;
  auto discs = [&](const char* name) {
    const Scenario s = parse_scenario("[init]\nkind = \"file\"\nfile = \"" + (dir / name).string() + "\"\n", "d.toml", {});
    return estimate_resources(s, with_memory(1e9)).discs;
  };
  EXPECT_EQ(discs("two.lammpstrj"), 2.0);
  EXPECT_LT(discs("liar.lammpstrj"), 20.0);
  fs::remove_all(dir);
}

long status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::stol(line.substr(std::string(key).size()));
  return -1;
}

// The estimate per disc bounds what packing 15880 discs, building the
// reference backend and running 200 steps really take (resident memory
// peak, reset before). Both scenes' estimates include the same base.
TEST(Resources, EstimatePerDiscBoundsARealPackingAndBackend) {
#if defined(__SANITIZE_ADDRESS__)
  // ASan's allocator (redzones, quarantine) roughly doubles the resident
  // memory (1199 B per disc against 655 estimated, measured in the asan
  // preset): the bound is about the program's own allocator.
  GTEST_SKIP() << "resident memory under AddressSanitizer is not the program's";
#endif
  const Scenario s = load_scenario(kStripes, {"tray.Lx=160", "tray.Ly=80", "run.duration=0.0012"});
  const Scenario tiny = load_scenario(kStripes, {"species.big.count=1", "species.small.count=1"});
  const double per_disc =
      (estimate_resources(s, with_memory(1e12)).bytes - estimate_resources(tiny, with_memory(1e12)).bytes) /
      estimate_resources(s, with_memory(1e12)).discs;
  const long rss0 = status_kb("VmRSS:");
  std::ofstream("/proc/self/clear_refs") << "5";  // VmHWM := VmRSS
  ASSERT_LE(status_kb("VmHWM:") - rss0, 1024) << "VmHWM was not reset";
  const DiscState init = build_initial_state(s);
  Simulation sim(make_backend(s, init, 1));
  ASSERT_TRUE(sim.start().ok());
  ASSERT_TRUE(sim.run_until(200).ok());
  const double measured = double(status_kb("VmHWM:") - rss0) * 1024 / double(init.size());
  std::printf("measured: %.0f B per disc of %zu discs (packing, state, reference, 200 steps); estimated %.0f\n",
              measured, init.size(), per_disc);
  EXPECT_LE(measured, per_disc);
}

}  // namespace
}  // namespace trayseg
