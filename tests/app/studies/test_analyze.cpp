// `trayseg analyze` (app/studies/analyze.hpp): a run folder or a dump file to
// analysis.csv/json, g_r.csv and interface_spectrum.csv; bad input exits 2
// and writes nothing.
#include "app/studies/analyze.hpp"
#include "physics/analysis/analysis.hpp"
#include "app/io/dump.hpp"
#include "tests/helpers.hpp"
#include "tests/physics/analysis/states.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace trayseg::test {
namespace {

namespace fs = std::filesystem;

std::size_t column(const std::string& name) {
  const auto it = std::find(kAnalysisColumns.begin(), kAnalysisColumns.end(), name);
  EXPECT_NE(it, kAnalysisColumns.end()) << name;
  return std::size_t(it - kAnalysisColumns.begin());
}

TEST(AnalyzeCli, RunFolderAndDumpFileGiveEveryColumn) {
  const fs::path run = fresh_dir("analyze_run");
  // 0.25 s of the stripes scene, a frame every drive period (1/12 s).
  ASSERT_EQ(run_trayseg("run " + kStripes + " --set run.duration=0.25 --set run.dt=4e-5 "
                        "--set run.dump_interval=0.0833333333333 --no-video --no-progress --out " + run.string()),
            0);
  const std::size_t frames = read_dump((run / "dump.lammpstrj").string()).size();
  ASSERT_GE(frames, 4u);
  ASSERT_EQ(run_trayseg("analyze " + run.string()), 0);
  const auto rows = read_csv_cells(run / "analysis.csv");
  ASSERT_EQ(rows.size(), frames + 1);
  ASSERT_EQ(rows[0], kAnalysisColumns);
  for (std::size_t k = 1; k < rows.size(); ++k) ASSERT_EQ(rows[k].size(), kAnalysisColumns.size()) << "row " << k;
  auto num = [&](std::size_t row, const char* name) {
    const std::string& c = rows[row][column(name)];
    return c.empty() ? std::nan("") : std::stod(c);
  };
  for (std::size_t k = 1; k < rows.size(); ++k) {
    EXPECT_EQ(num(k, "n_big"), 306.0);
    EXPECT_EQ(num(k, "n_small"), 687.0);
    EXPECT_EQ(num(k, "stroboscopic"), 1.0) << "row " << k;  // every frame is one period apart
    if (k > 1) {
      EXPECT_GT(num(k, "kT_big"), 0.0) << "row " << k;  // masses from scenario.toml (the start is at rest)
    }
    EXPECT_TRUE(std::isfinite(num(k, "kT_small"))) << "row " << k;
    EXPECT_EQ(rows[k][column("structure")], "liquid");
    EXPECT_EQ(rows[k][column("orientation")], "none");
    EXPECT_LT(std::fabs(num(k, "order")), 0.5);
    EXPECT_NEAR(num(k, "g_peak1_r"), 1.0, 0.05);
    if (k > 1) {
      EXPECT_GT(num(k, "t"), num(k - 1, "t"));
    }
  }
  EXPECT_EQ(num(1, "msd"), 0.0);
  EXPECT_GT(num(rows.size() - 1, "msd"), 0.0);
  std::ifstream jf(run / "analysis.json");
  const nlohmann::json j = nlohmann::json::parse(jf);
  EXPECT_EQ(j["frames"].get<std::size_t>(), frames);
  EXPECT_EQ(j["msd"]["frames_used"].get<std::size_t>(), frames);
  EXPECT_EQ(j["g_r"]["r_over_D"].size(), 80u);
  EXPECT_EQ(j["g_r"]["average_frames"].get<std::size_t>(), frames - frames / 2);
  EXPECT_EQ(j["g_r"]["classification"]["phase"], "liquid");
  EXPECT_EQ(j["final"]["n_big"].get<double>(), 306.0);
  EXPECT_EQ(read_csv_cells(run / "g_r.csv").size(), 81u);
  {  // one spectrum row per frame: t and |h_m| for m = 1..n_bins / 4 (40 bins of 1 cm: 10 modes)
    const auto spec = read_csv_cells(run / "interface_spectrum.csv");
    ASSERT_EQ(spec.size(), frames + 1);
    ASSERT_EQ(spec[0].size(), 11u);
    EXPECT_EQ(spec[0][0], "t");
    EXPECT_EQ(spec[0][1], "h1");
    EXPECT_EQ(spec.back()[0], rows.back()[column("t")]);
  }
  std::printf("measured: analyze of 0.25 s of stripes: final order %s, m* %s, psi6 local %s, msd %s cm^2, kT_big %s erg\n",
              rows.back()[column("order")].c_str(), rows.back()[column("m_star")].c_str(),
              rows.back()[column("psi6_local")].c_str(), rows.back()[column("msd")].c_str(),
              rows.back()[column("kT_big")].c_str());

  // The dump file alone: no scenario, so no masses (kT empty) and no drive
  // (every frame in the MSD); --out FILE.csv puts the others beside it.
  const fs::path other = fresh_dir("analyze_other");
  ASSERT_EQ(run_trayseg("analyze " + (run / "dump.lammpstrj").string() + " --out " + (other / "a.csv").string()), 0);
  const auto r2 = read_csv_cells(other / "a.csv");
  ASSERT_EQ(r2.size(), frames + 1);
  EXPECT_EQ(r2.back()[column("kT_big")], "");
  EXPECT_EQ(r2.back()[column("order")], rows.back()[column("order")]);
  EXPECT_TRUE(fs::is_regular_file(other / "a.json"));
  EXPECT_TRUE(fs::is_regular_file(other / "a_g_r.csv"));
  EXPECT_TRUE(fs::is_regular_file(other / "a_interface_spectrum.csv"));
  fs::remove_all(other);
  fs::remove_all(run);
}

TEST(AnalyzeCli, BadInputExitsTwoAndWritesNothing) {
  const fs::path dir = fresh_dir("analyze_bad");
  fs::create_directories(dir / "empty");
  {
    std::ofstream(dir / "bad.lammpstrj") << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nnonsense\n";
  }
  const fs::path out = dir / "out";
  EXPECT_EQ(run_trayseg("analyze " + (dir / "missing").string() + " --out " + out.string()), 2);
  EXPECT_EQ(run_trayseg("analyze " + (dir / "empty").string() + " --out " + out.string()), 2);
  EXPECT_EQ(run_trayseg("analyze " + (dir / "bad.lammpstrj").string() + " --out " + out.string()), 2);
  EXPECT_EQ(run_trayseg("analyze " + (dir / "bad.lammpstrj").string() + " --gr-bin -1 --out " + out.string()), 2);
  EXPECT_EQ(run_trayseg("analyze"), 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::is_empty(dir / "empty"));
  // The library call names the file at fault.
  AnalyzeOptions o;
  o.input = (dir / "bad.lammpstrj").string();
  try {
    analyze(o);
    ADD_FAILURE() << "no error";
  } catch (const AnalyzeError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.lammpstrj"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// A scenario file given instead of a run folder: exit 2, nothing written, and
// the message (its subject) says to run it first, with the command.
TEST(AnalyzeCli, ScenarioFileIsRefusedWithTheRunCommand) {
  const fs::path out = fresh_dir("analyze_scenario_out");
  EXPECT_EQ(run_trayseg("analyze " + kStripes + " --out " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out));
  // Also without the .toml name: the text reads as TOML.
  const fs::path copy = temp_path("analyze_scenario.cfg");
  fs::copy_file(kStripes, copy, fs::copy_options::overwrite_existing);
  for (const std::string& input : {kStripes, copy.string()}) {
    AnalyzeOptions o;
    o.input = input;
    o.out = out.string();
    try {
      analyze(o);
      ADD_FAILURE() << "no error for " << input;
    } catch (const AnalyzeError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("scenario file"), std::string::npos) << m;
      EXPECT_NE(m.find("trayseg run " + input), std::string::npos) << m;
    }
  }
  EXPECT_FALSE(fs::exists(out));
  fs::remove(copy);
}

TEST(AnalyzeCli, HandMadeStripesDumpGivesThreeStripes) {
  // A dump of the three-stripe state (two frames, 1 s apart), without a
  // scenario: m* = 3, wavelength 13.33 cm, perpendicular, order ~0.94.
  const fs::path dir = empty_dir("analyze_stripes");
  const DiscState d = stripes(3, 6, 0.95);
  {
    std::ofstream f(dir / "dump.lammpstrj");
    write_dump_frame(f, 0.0, 0, kLx, kLy, d);
    write_dump_frame(f, 1.0, 1000, kLx, kLy, d);
  }
  AnalyzeOptions o;
  o.input = dir.string();
  const AnalyzeResult r = analyze(o);
  EXPECT_EQ(r.frames, 2u);
  const auto rows = read_csv_cells(r.csv);
  ASSERT_EQ(rows.size(), 3u);
  const auto& last = rows[2];
  EXPECT_EQ(last[column("m_star")], "3");
  EXPECT_NEAR(std::stod(last[column("wavelength")]), kLx / 3, 1e-6);
  EXPECT_EQ(last[column("orientation")], "perpendicular");
  EXPECT_NEAR(std::stod(last[column("order")]), segregation_order(d, kLx, kLy).order, 1e-8);
  EXPECT_EQ(std::stod(last[column("msd")]), 0.0);  // nothing moved
  EXPECT_EQ(last[column("kT_big")], "");          // no scenario: no masses
  fs::remove_all(dir);
}

}  // namespace
}  // namespace trayseg::test
