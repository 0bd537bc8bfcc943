// `trayseg depletion` (Fig. 2) on small inputs, through the binary: the
// gap list, the depletion force at contact, and a blow-up, which ends the
// command as it ends `trayseg run`.
#include "app/studies/depletion.hpp"
#include "app/io/scenario.hpp"
#include "tests/helpers.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace trayseg {
namespace {

namespace fs = std::filesystem;

using test::fresh_dir;
using test::kDiscardOutput;
using test::lines_of;
using test::read_csv_cells;
using test::run_trayseg;

const std::string kDepletion = std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/depletion.toml";

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(test::read_text(p)); }

TEST(Depletion, GapListsAreParsedOrRefused) {
  const std::vector<double> g = parse_gaps("0:0.05:0.2");
  ASSERT_EQ(g.size(), 5u);
  EXPECT_DOUBLE_EQ(g[4], 0.2);
  EXPECT_EQ(parse_gaps("0,0.3,1").size(), 3u);
  for (const char* bad : {"0:0:1", "1:0.1:0", "0,-1", "0,0.5,0.4", "a,b", "0.5", "0:1"})
    EXPECT_THROW(parse_gaps(bad), ScenarioError) << bad;
}

// Two big discs touching in a bath at Phi_s = 0.6 attract (the depletion
// force at contact), and the potential is zero at the largest gap.
TEST(Depletion, TouchingPairIsAttracted) {
  const fs::path out = fresh_dir("depletion");
  ASSERT_EQ(run_trayseg("depletion " + kDepletion + " --gaps 0,1.5 --equilibrate 0.5 --set run.duration=4 --threads 2 "
                        "--no-progress --out " + out.string(), kDiscardOutput),
            0);
  const auto rows = read_csv_cells(out / "depletion.csv");
  ASSERT_EQ(rows.size(), 3u);
  ASSERT_EQ(rows[0][0], "gap_cm");
  const double F0 = std::stod(rows[1][1]), err0 = std::stod(rows[1][2]);
  std::printf("measured: depletion force at contact %.3f +- %.3f dyn (4 s average)\n", F0, err0);
  EXPECT_GT(err0, 0.0);
  EXPECT_LT(F0, -3 * err0);
  EXPECT_EQ(std::stod(rows[2][3]), 0.0);  // V(r_max) = 0
  EXPECT_TRUE(fs::exists(out / "depletion.json"));
  EXPECT_TRUE(fs::exists(out / "depletion.png"));
  // The same command on the same folder is refused (it is not empty).
  EXPECT_EQ(run_trayseg("depletion " + kDepletion + " --gaps 0,1.5 --out " + out.string(), kDiscardOutput), 2);
  EXPECT_EQ(
      run_trayseg("depletion " + kDepletion + " --gaps 0,-1 --out " + fresh_dir("dep_bad").string(), kDiscardOutput),
      2);
  fs::remove_all(out);
}

// A drive far too strong for the bath (A = 2e5 cm at 12 Hz) blows up by
// the first guard check (step 250, t = 0.01 s): every small disc is then
// faster than the guard's 1e5 cm/s (about 6e5), the big ones are not (about
// 2.5e4), so the first disc that fails is the first small one, disc 2, in
// depletion's fixed-pair state and in the mixed state of `trayseg run` alike.
// depletion ends as run does: exit 1, the driver's message after "error: "
// on stderr, status "failed" with the same failure details.
TEST(Depletion, BlowUpEndsTheCommandAsRunDoes) {
  const fs::path dep = fresh_dir("depletion_blowup"), run = fresh_dir("depletion_blowup_run");
  const fs::path dep_err = test::temp_path("dep_err"), run_err = test::temp_path("run_err");
  const std::string sets = " --set tray.amplitude=2e5 --set run.duration=0.1 --set run.series_interval=1 --no-progress";
  ASSERT_EQ(run_trayseg("depletion " + kDepletion + " --gaps 0,1 --equilibrate 0.05 --threads 2" + sets + " --out " +
                            dep.string(), ">/dev/null 2>" + dep_err.string()),
            1);
  ASSERT_EQ(
      run_trayseg("run " + kDepletion + sets + " --no-video --out " + run.string(), ">/dev/null 2>" + run_err.string()),
      1);
  const nlohmann::json d = read_json(dep / "depletion.json"), r = read_json(run / "summary.json");
  EXPECT_EQ(d["status"], "failed");
  EXPECT_EQ(r["status"], "failed");
  EXPECT_FALSE(fs::exists(dep / "depletion.csv"));
  const nlohmann::json &dd = d["failure_details"], &rd = r["failure_details"];
  std::printf("measured: depletion: %s\nmeasured: run:       %s\n", std::string(d["failure"]).c_str(),
              std::string(r["failure"]).c_str());
  EXPECT_EQ(dd["gap_cm"], 0.0);  // the first gap in --gaps order
  for (const char* key : {"disc", "dump_id", "step", "time", "backend", "likely_cause"})
    EXPECT_EQ(dd[key], rd[key]) << key;
  EXPECT_EQ(dd["disc"], 2);
  EXPECT_EQ(dd["step"], 250);
  // Both print the message as the line after "error: ".
  const std::vector<std::string> de = lines_of(dep_err), re = lines_of(run_err);
  EXPECT_NE(std::find(de.begin(), de.end(), "error: " + std::string(d["failure"])), de.end());
  EXPECT_NE(std::find(re.begin(), re.end(), "error: " + std::string(r["failure"])), re.end());
  for (const fs::path& p : {dep, run, dep_err, run_err}) fs::remove_all(p);
}

}  // namespace
}  // namespace trayseg
