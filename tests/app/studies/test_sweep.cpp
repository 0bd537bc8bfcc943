// `trayseg sweep` (Fig. 1's phase diagram), on small inputs, through the
// binary: points, refusals, resuming, seed ensembles, the stroboscopic MSD.
#include "tests/helpers.hpp"

#include "app/io/dump.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace trayseg {
namespace {

namespace fs = std::filesystem;

using test::fresh_dir;
using test::kStripes;
using test::read_csv_cells;

// Exit code of `trayseg ARGS`, its output discarded.
int run_binary(const std::string& args) { return test::run_trayseg(args, test::kDiscardOutput); }

// The cell of `row` in the column named `name` (header row 0).
std::string cell(const std::vector<std::vector<std::string>>& rows, std::size_t row, const std::string& name) {
  const auto& h = rows.at(0);
  for (std::size_t k = 0; k < h.size(); ++k)
    if (h[k] == name) return k < rows.at(row).size() ? rows[row][k] : std::string();
  ADD_FAILURE() << "no column " << name;
  return "";
}

// Two points, one refused (it cannot be packed); the sweep resumes without
// rerunning a completed point, and refuses a folder of another sweep.
TEST(Sweep, RunsPointsResumesAndRefusesAnotherSweep) {
  const fs::path out = fresh_dir("sweep");
  const std::string common = "sweep " + kStripes + " --set run.duration=0.5 --set run.dt=4e-5 --window 0.5 "
                             "--jobs 2 --no-progress --out " + out.string();
  ASSERT_EQ(run_binary(common + " --grid species.small.area_fraction=0.1,0.9 --grid species.big.area_fraction=0.1"), 0);
  const auto rows = read_csv_cells(out / "phase_diagram.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(cell(rows, 1, "status"), "completed");
  EXPECT_EQ(cell(rows, 2, "status"), "refused");
  const std::string cls = cell(rows, 1, "class");
  EXPECT_TRUE(cls == "M" || cls == "LS" || cls == "CS" || cls == "G") << cls;
  EXPECT_TRUE(fs::exists(out / "phase_diagram.png"));
  const auto stamp = fs::last_write_time(out / "p000" / "summary.json");
  ASSERT_EQ(run_binary(common + " --grid species.small.area_fraction=0.1,0.9 --grid species.big.area_fraction=0.1"), 0);
  EXPECT_EQ(fs::last_write_time(out / "p000" / "summary.json"), stamp);  // not rerun
  EXPECT_EQ(run_binary(common + " --grid species.small.area_fraction=0.2"), 2);
  EXPECT_EQ(run_binary(common + " --grid no.such_key=1,2"), 2);
  fs::remove_all(out);
  // A grid value wrong on its own (a typo) stops the sweep before any run,
  // where a point that cannot be packed was left out above.
  EXPECT_EQ(run_binary(common + " --grid species.small.area_fraction=0.1,abc"), 2);
  EXPECT_FALSE(fs::exists(out));
}

// --no-run writes the table of the points completed so far and starts no
// run: a point whose folder is gone is listed as missing, not run again.
TEST(Sweep, NoRunTabulatesWhatIsCompletedWithoutRunning) {
  const fs::path out = fresh_dir("sweep_no_run");
  const std::string common = "sweep " + kStripes + " --set run.duration=0.3 --set run.dt=4e-5 --window 0.3 "
                             "--jobs 2 --no-progress --grid species.small.area_fraction=0.1,0.2 "
                             "--grid species.big.area_fraction=0.1 --out " + out.string();
  EXPECT_EQ(run_binary(common + " --no-run"), 2);  // no sweep there yet
  EXPECT_FALSE(fs::exists(out / "phase_diagram.csv"));
  ASSERT_EQ(run_binary(common), 0);
  fs::remove_all(out / "p001");
  fs::remove(out / "phase_diagram.csv");
  const auto stamp = fs::last_write_time(out / "p000" / "summary.json");
  ASSERT_EQ(run_binary(common + " --no-run"), 0);
  EXPECT_FALSE(fs::exists(out / "p001"));  // not run again
  EXPECT_EQ(fs::last_write_time(out / "p000" / "summary.json"), stamp);
  const auto rows = read_csv_cells(out / "phase_diagram.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(cell(rows, 1, "status"), "completed");
  EXPECT_FALSE(cell(rows, 1, "class").empty());
  EXPECT_EQ(cell(rows, 2, "status"), "missing");
  EXPECT_TRUE(cell(rows, 2, "class").empty()) << cell(rows, 2, "class");
  fs::remove_all(out);
}

// phase_diagram.csv's stationarity is analyze's, with the same window, and
// a rerun on the folder with another --stationary-window reclassifies the
// points without rerunning them.
TEST(Sweep, StationarityAgreesWithAnalyzeAndFollowsTheWindow) {
  const fs::path out = fresh_dir("sweep_stationary");
  const std::string common = "sweep " + kStripes + " --set run.duration=3 --set run.dt=4e-5 --window 1 "
                             "--grid species.small.area_fraction=0.1 --grid species.big.area_fraction=0.1 "
                             "--jobs 1 --no-progress --out " + out.string();
  ASSERT_EQ(run_binary(common + " --stationary-window 100"), 0);
  auto rows = read_csv_cells(out / "phase_diagram.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(cell(rows, 1, "stationary"), "0");  // 3 s of frames, a 100-s window
  EXPECT_EQ(cell(rows, 1, "stationary_since"), "nan");
  const auto stamp = fs::last_write_time(out / "p000" / "summary.json");
  ASSERT_EQ(run_binary(common + " --stationary-window 1"), 0);
  EXPECT_EQ(fs::last_write_time(out / "p000" / "summary.json"), stamp);  // not rerun
  rows = read_csv_cells(out / "phase_diagram.csv");
  const fs::path json = out / "analysis" / "analysis.json";
  ASSERT_EQ(run_binary("analyze " + (out / "p000").string() + " --stationary-window 1 --out " +
                       (out / "analysis").string()), 0);
  const auto st = nlohmann::json::parse(test::read_text(json))["stationarity"];
  const bool stationary = st["stationary"].get<bool>();
  EXPECT_EQ(cell(rows, 1, "stationary"), stationary ? "1" : "0") << st.dump();
  if (stationary) EXPECT_NEAR(std::stod(cell(rows, 1, "stationary_since")), st["since"].get<double>(), 1e-9);
  else EXPECT_EQ(cell(rows, 1, "stationary_since"), "nan");
  fs::remove_all(out);
}

// --from continues a sweep's points: each new point starts from the last
// frame of the completed point with its grid values (any subset of that
// grid), to the bit; values that sweep did not run, or a folder without a
// sweep, are refused before any run. Continuing a run on its own scenario
// file is allowed, its area fractions checked against the dump.
TEST(Sweep, FromContinuesEachPointFromItsLastFrame) {
  const fs::path first = fresh_dir("sweep_from_first"), next = fresh_dir("sweep_from_next");
  const std::string common = "sweep " + kStripes + " --set run.duration=0.5 --set run.dt=4e-5 --window 0.5 "
                             "--jobs 2 --no-progress --grid species.big.area_fraction=0.1 ";
  ASSERT_EQ(run_binary(common + "--grid species.small.area_fraction=0.1,0.2 --out " + first.string()), 0);
  // The second value only, written otherwise ("0.20"), with another seed.
  ASSERT_EQ(run_binary(common + "--grid species.small.area_fraction=0.20 --set run.seed=7 --from " +
                       first.string() + " --out " + next.string()), 0);
  const std::vector<DumpFrame> before = read_dump((first / "p001" / "dump.lammpstrj").string());
  const std::vector<DumpFrame> after = read_dump((next / "p000" / "dump.lammpstrj").string());
  ASSERT_FALSE(before.empty());
  ASSERT_FALSE(after.empty());
  const DiscState& a = before.back().discs;
  const DiscState& b = after.front().discs;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.x[i], b.x[i]) << i;
    ASSERT_EQ(a.y[i], b.y[i]) << i;
    ASSERT_EQ(a.vx[i], b.vx[i]) << i;
    ASSERT_EQ(a.vy[i], b.vy[i]) << i;
    ASSERT_EQ(a.species[i], b.species[i]) << i;
  }
  EXPECT_EQ(after.front().time, 0.0);
  EXPECT_NE(after.back().discs.x, b.x);  // it ran
  const auto rows = read_csv_cells(next / "phase_diagram.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(cell(rows, 1, "species.small.area_fraction"), "0.20");
  EXPECT_EQ(cell(rows, 1, "status"), "completed");
  // An axis the first sweep did not have is free: two seeds from one point.
  const fs::path seeds = fresh_dir("sweep_from_seeds");
  ASSERT_EQ(run_binary(common + "--grid species.small.area_fraction=0.2 --grid run.seed=7,8 --from " +
                       first.string() + " --out " + seeds.string()), 0);
  for (const char* p : {"p000", "p001"}) {
    const std::vector<DumpFrame> start = read_dump((seeds / p / "dump.lammpstrj").string());
    ASSERT_FALSE(start.empty());
    EXPECT_EQ(start.front().discs.x, a.x) << p;
  }
  EXPECT_NE(read_dump((seeds / "p000" / "dump.lammpstrj").string()).back().discs.x,
            read_dump((seeds / "p001" / "dump.lammpstrj").string()).back().discs.x);  // two noise histories
  fs::remove_all(seeds);
  // Bad input, before any run: a value the first sweep did not run, values
  // that name two of its points, a folder that holds no sweep, a point that
  // is not completed.
  const fs::path bad = test::fresh_dir("sweep_from_bad");
  EXPECT_EQ(run_binary("sweep " + kStripes + " --set run.duration=0.5 --grid species.big.area_fraction=0.1 "
                       "--set run.seed=7 --no-progress --from " + first.string() + " --out " + bad.string()), 2);
  EXPECT_EQ(run_binary(common + "--grid species.small.area_fraction=0.3 --set run.seed=7 --from " +
                       first.string() + " --out " + bad.string()), 2);
  EXPECT_EQ(run_binary(common + "--grid species.small.area_fraction=0.1 --from " + (first / "p000").string() +
                       " --out " + bad.string()), 2);
  fs::remove(first / "p000" / "summary.json");
  EXPECT_EQ(run_binary(common + "--grid species.small.area_fraction=0.1 --set run.seed=7 --from " +
                       first.string() + " --out " + bad.string()), 2);
  EXPECT_FALSE(fs::exists(bad));
  // A run of the scene's own file from a dump: its area fractions must be
  // the dump's (0.1 and 0.2 here).
  const std::string from_run = "run " + kStripes + " --set run.duration=0.05 --set run.dt=4e-5 --no-video "
                               "--no-progress --set species.big.area_fraction=0.1 --set init.kind=file "
                               "--set init.file=" + (first / "p001").string() + " --out ";
  EXPECT_EQ(run_binary(from_run + (bad / "agree").string() + " --set species.small.area_fraction=0.2"), 0);
  EXPECT_EQ(run_binary(from_run + (bad / "differ").string() + " --set species.small.area_fraction=0.3"), 2);
  EXPECT_FALSE(fs::exists(bad / "differ" / "summary.json"));
  fs::remove_all(first);
  fs::remove_all(next);
  fs::remove_all(bad);
}

// A run.seed axis pools each setting's seeds into ensemble.csv: the mean and
// standard error there are those of the points in phase_diagram.csv.
TEST(Sweep, PoolsSeedsIntoAnEnsemblePerSetting) {
  const fs::path out = fresh_dir("sweep_ensemble");
  ASSERT_EQ(run_binary("sweep " + kStripes + " --set run.duration=0.3 --set run.dt=4e-5 --window 0.3 --jobs 2"
                       " --no-progress --grid run.seed=1,2,3 --grid tray.frequency=12,16 --out " + out.string()), 0);
  const auto points = read_csv_cells(out / "phase_diagram.csv");
  const auto ens = read_csv_cells(out / "ensemble.csv");
  ASSERT_EQ(points.size(), 7u);
  ASSERT_EQ(ens.size(), 3u);
  ASSERT_EQ(ens[0][0], "tray.frequency");
  for (std::size_t row = 1; row <= 2; ++row) {
    const std::string freq = cell(ens, row, "tray.frequency");
    std::vector<double> order;
    for (std::size_t p = 1; p < points.size(); ++p)
      if (cell(points, p, "tray.frequency") == freq) order.push_back(std::stod(cell(points, p, "order")));
    ASSERT_EQ(order.size(), 3u) << freq;
    EXPECT_EQ(cell(ens, row, "seeds"), "3");
    EXPECT_EQ(cell(ens, row, "completed"), "3");
    const double mean = (order[0] + order[1] + order[2]) / 3;
    double ss = 0;
    for (double v : order) ss += (v - mean) * (v - mean);
    const double sem = std::sqrt(ss / 2) / std::sqrt(3.0);
    EXPECT_NEAR(std::stod(cell(ens, row, "order_mean")), mean, 1e-3) << freq;  // phase_diagram.csv rounds to 4 digits
    EXPECT_NEAR(std::stod(cell(ens, row, "order_sem")), sem, 1e-3) << freq;
  }
  fs::remove_all(out);
}

// The stroboscopic MSD (and with it the G class) at a time step that does
// not divide the dump interval: at dt = 3e-5 the frames fall at 0.24999 s,
// 0.49998 s (8333 steps apart) and the run's end, 0.50001 s (16667 steps),
// up to 2.4e-4 periods of the 12 Hz drive off whole periods. Both points have an MSD; the rule of 1e-6 relative
// that sweep had left it NaN at 3e-5 (a single frame, t = 0).
TEST(Sweep, StroboscopicMsdAtATimeStepThatDoesNotDivideTheInterval) {
  const fs::path out = fresh_dir("sweep_strobe");
  ASSERT_EQ(run_binary("sweep " + kStripes + " --set run.duration=0.5 --set run.dump_interval=0.25 --window 0.5"
                       " --jobs 2 --no-progress --grid run.dt=4e-5,3e-5 --out " + out.string()), 0);
  const auto rows = read_csv_cells(out / "phase_diagram.csv");
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t row = 1; row <= 2; ++row) {
    EXPECT_EQ(cell(rows, row, "status"), "completed");
    const double msd = std::stod(cell(rows, row, "msd_over_Db2"));
    std::printf("measured: run.dt=%s: msd over 0.5 s = %.4g D_b^2\n", cell(rows, row, "run.dt").c_str(), msd);
    EXPECT_TRUE(std::isfinite(msd)) << "run.dt=" << cell(rows, row, "run.dt");
    EXPECT_GT(msd, 0.0);
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace trayseg
