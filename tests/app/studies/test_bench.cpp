// `trayseg bench` (app/studies/bench.hpp) on a small tray.
#include "tests/helpers.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

namespace trayseg::test {
namespace {

namespace fs = std::filesystem;

fs::path bench_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("trayseg_bench_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string bench_command_line(const std::string& args) {
  return std::string(TRAYSEG_BINARY) + " bench " + TRAYSEG_SOURCE_DIR + "/scenarios/stripes.toml " + args +
         " 2>&1; echo rc=$?";
}

// The bench on a small tray: threads give the same bits, and the machine's
// own ceiling (independent single-thread copies, one per core) is measured.
TEST(BenchCommand, ComparesThreadsWithIndependentCopies) {
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "one core: no ceiling to measure";
  const std::string log = run_capture(std::string(TRAYSEG_BINARY) + " bench " + TRAYSEG_SOURCE_DIR +
                                      "/scenarios/stripes.toml --set tray.Lx=10 --set tray.Ly=10"
                                      " --seconds 0.05 --rounds 1 2>&1; echo rc=$?");
  // Exit 0: every thread count gave bit-identical final states (1 if not).
  EXPECT_NE(log.find("rc=0"), std::string::npos) << log;
  const std::regex ceiling(R"(threads 2: x[0-9.]+ of the fastest single thread .*; 2 independent copies at once do x([0-9.]+))");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, ceiling)) << log;
  EXPECT_GT(std::stod(m[1]), 0.5) << log;  // two cores together do more than half of one
  // The same comparisons round by round, with their median.
  const std::regex rounds(R"(threads 2 against 2 copies at once of the same round: ([0-9]+)%  \(median ([0-9]+)%\))");
  ASSERT_TRUE(std::regex_search(log, m, rounds)) << log;
  EXPECT_EQ(m[1], m[2]) << log;  // one round: its ratio is the median
  EXPECT_GT(std::stod(m[1]), 0.0) << log;
  EXPECT_NE(log.find("threads 2 against threads 1 of the same round: x"), std::string::npos) << log;
}

// --scale, --box2d-glue and --json in one run on a small tray: every part
// is in the JSON file, and its figures agree with each other.
TEST(BenchCommand, ScaleGlueAndJsonAreConsistent) {
  const fs::path dir = bench_dir("json");
  const fs::path file = dir / "bench.json";
  const std::string log = run_capture(bench_command_line(
      "--set tray.Lx=10 --set tray.Ly=10 --seconds 0.02 --rounds 2 --threads 1 --no-per-core "
      "--scale 4,1 --scale-warmup 0.002 --box2d-glue --json " + file.string()));
  ASSERT_NE(log.find("rc=0"), std::string::npos) << log;
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str());
  const nlohmann::json& b = j.at("bench");
  ASSERT_EQ(b.at("threads").size(), 1u);
  EXPECT_EQ(b.at("threads")[0].at("threads"), 1);
  EXPECT_EQ(b.at("threads")[0].at("round_rates").size(), 2u);
  EXPECT_TRUE(b.at("bit_identical").get<bool>());

  // The sizes, smallest first: F = 1 is the bench's own tray, F = 4 has
  // twice its sides and about four times its discs (each species' count
  // is rounded on its own).
  const nlohmann::json& sizes = j.at("scale").at("sizes");
  ASSERT_EQ(sizes.size(), 2u) << sizes;
  const nlohmann::json &a = sizes[0], &c = sizes[1];
  EXPECT_EQ(a.at("factor"), 1.0);
  EXPECT_EQ(c.at("factor"), 4.0);
  EXPECT_EQ(a.at("discs"), b.at("discs"));
  EXPECT_EQ(c.at("Lx"), 2 * a.at("Lx").get<double>());
  EXPECT_EQ(c.at("Ly"), 2 * a.at("Ly").get<double>());
  const long na = a.at("discs"), nc = c.at("discs");
  EXPECT_LE(std::abs(nc - 4 * na), 4) << na << " " << nc;
  for (const nlohmann::json& z : sizes) {
    const std::vector<double> rates = z.at("round_rates"), rel = z.at("cost_relative_rounds");
    ASSERT_EQ(rates.size(), 2u);
    ASSERT_EQ(rel.size(), 2u);
    for (double r : rates) EXPECT_GT(r, 0);
    EXPECT_EQ(z.at("best_rate").get<double>(), *std::max_element(rates.begin(), rates.end()));
    for (std::size_t k = 0; k < 2; ++k)
      EXPECT_NEAR(rel[k], a.at("round_rates")[k].get<double>() / rates[k], 1e-12 * rel[k]);
    EXPECT_NEAR(z.at("cost_relative").get<double>(), 0.5 * (rel[0] + rel[1]), 1e-12);  // the median of two
    const std::vector<double> cpu = z.at("round_cpu_rates"), rel_cpu = z.at("cost_relative_cpu_rounds");
    ASSERT_EQ(rel_cpu.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_GE(cpu[k], rates[k] * (1 - 1e-3));  // a thread's CPU time is at most the wall time (clock granularity aside)
      EXPECT_NEAR(rel_cpu[k], a.at("round_cpu_rates")[k].get<double>() / cpu[k], 1e-12 * rel_cpu[k]);
    }
    EXPECT_GT(z.at("pack_seconds").get<double>(), 0);
    EXPECT_GT(z.at("pack_cpu_seconds").get<double>(), 0);
    // Memory from /proc/self/status: the peak is at least what stays resident.
    ASSERT_TRUE(z.at("peak_bytes").is_number()) << z;
    EXPECT_GE(z.at("peak_bytes").get<double>(), z.at("resident_bytes").get<double>());
    EXPECT_DOUBLE_EQ(z.at("peak_bytes_per_disc").get<double>(), z.at("peak_bytes").get<double>() / z.at("discs").get<double>());
    EXPECT_FALSE(z.at("profile").empty());
  }
  // Both sizes are measured on the same window of simulated time after
  // their warm-up; the smaller one repeats it at least as often.
  EXPECT_EQ(a.at("window_steps"), c.at("window_steps"));
  EXPECT_GE(c.at("window_steps").get<long>(), 20);
  EXPECT_GE(c.at("windows_per_round").get<long>(), 1);
  EXPECT_GE(a.at("windows_per_round").get<long>(), c.at("windows_per_round").get<long>());
  EXPECT_EQ(a.at("cost_relative"), 1.0);
  EXPECT_EQ(a.at("cost_relative_cpu"), 1.0);
  EXPECT_EQ(j.at("scale").at("extrapolated").at("discs"), 1e6);

  // The Box2D glue: the same tray, and the overhead split into its two parts.
  const nlohmann::json& g = j.at("box2d_glue");
  EXPECT_EQ(g.at("discs"), b.at("discs"));
  const std::vector<double> ratio = g.at("ratio_rounds"), out = g.at("outside_step_rounds"),
                            ins = g.at("inside_step_rounds");
  ASSERT_EQ(ratio.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_GT(ratio[k], 0);
    EXPECT_NEAR(out[k] + ins[k], ratio[k] - 1, 1e-9);
  }
  EXPECT_DOUBLE_EQ(g.at("overhead").get<double>(), g.at("ratio").get<double>() - 1);
  fs::remove_all(dir);
}

// Bad values of the new options: exit 2 with a message naming the option,
// before any work starts (no "bench:" line) and without writing the JSON file.
TEST(BenchCommand, BadScaleAndJsonOptionsExit2) {
  const fs::path dir = bench_dir("bad");
  const std::string file = (dir / "b.json").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--scale 0", "'0' must be > 0"},
      {"--scale 1,x", "'x' is not a number"},
      {"--scale -4", "must be > 0"},
      {"--scale 4,1,4", "--scale: the factor 4 is given twice"},
      {"--scale 1 --scale-warmup 0", "must be > 0"},
      {"--scale 1,4 --set species.big.count=20", "species.big.count' fixes the number of discs"},
      {"--scale 1,1e12", "--scale 1000000000000:"},
      {"--json " + (dir / "missing" / "b.json").string(), "does not exist"},
      {"--json " + dir.string(), "is a folder"},
  };
  for (const auto& [args, message] : cases) {
    const bool json = args.rfind("--json", 0) == 0;
    const std::string log = run_capture(bench_command_line(json ? args : args + " --json " + file));
    SCOPED_TRACE(args);
    EXPECT_NE(log.find("rc=2"), std::string::npos) << log;
    EXPECT_NE(log.find(message), std::string::npos) << log;
    EXPECT_EQ(log.find("bench:"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(file));
  }
  fs::remove_all(dir);
}

// --lammps: rounds of one reference thread and one LAMMPS process, each
// round's ratio is the two rates' quotient, and the median is recorded.
TEST(BenchCommand, LammpsRoundsAreRecordedWithTheirRatio) {
  if (run_capture("command -v lmp >/dev/null && echo found").find("found") == std::string::npos)
    GTEST_SKIP() << "no lmp on PATH (Debian package lammps)";
  const fs::path dir = bench_dir("lammps");
  const fs::path file = dir / "bench.json";
  const std::string log = run_capture(bench_command_line(
      "--set tray.Lx=20 --set tray.Ly=10 --threads 1 --no-per-core --rounds 2 --seconds 0.2 --lammps --json " +
      file.string()));
  ASSERT_NE(log.find("rc=0"), std::string::npos) << log;
  std::ifstream f(file);
  const nlohmann::json j = nlohmann::json::parse(f);
  const nlohmann::json& l = j.at("lammps");
  const std::vector<double> ours = l.at("reference_round_rates"), theirs = l.at("lammps_round_rates"),
                            ratio = l.at("ratio_rounds");
  ASSERT_EQ(ratio.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_GT(ours[k], 0);
    EXPECT_GT(theirs[k], 0);
    EXPECT_NEAR(ratio[k], ours[k] / theirs[k], 1e-12 * ratio[k]);
  }
  EXPECT_NEAR(l.at("ratio_median").get<double>(), 0.5 * (ratio[0] + ratio[1]), 1e-12 * ratio[0]);
  EXPECT_NE(log.find("reference against LAMMPS, same core, same rounds: median x"), std::string::npos) << log;
  // Its decks are removed with their folder (named by the bench's pid; no other test makes one).
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
    EXPECT_NE(e.path().filename().string().rfind("trayseg-bench-lammps-", 0), 0u) << e.path();
  fs::remove_all(dir);
}

// --lammps without a LAMMPS binary, or on the Box2D backend: exit 2 before any work.
TEST(BenchCommand, LammpsWithoutLmpOrOnBox2DExits2) {
  const std::string none = run_capture("env PATH=/nonexistent TRAYSEG_LMP= " +
                                       bench_command_line("--threads 1 --no-per-core --lammps"));
  EXPECT_NE(none.find("rc=2"), std::string::npos) << none;
  EXPECT_NE(none.find("--lammps: no LAMMPS binary"), std::string::npos) << none;
  EXPECT_EQ(none.find("bench:"), std::string::npos) << none;
  const std::string box2d = run_capture(bench_command_line("--set run.backend=box2d --lammps"));
  EXPECT_NE(box2d.find("rc=2"), std::string::npos) << box2d;
  EXPECT_NE(box2d.find("LAMMPS is compared with the reference backend"), std::string::npos) << box2d;
  EXPECT_EQ(box2d.find("bench:"), std::string::npos) << box2d;
}

}  // namespace
}  // namespace trayseg::test
