// `trayseg stability` (issue 6): the hard cases that fit in CI, each on the
// backends it lists, shortened 5x (--quick). Every row must meet its case's
// expectation (app/studies/stability.cpp), and the failures that are expected must
// come with the guard's or the scenario check's message. The dense and
// glassy cases (tens of seconds each) are left to the report; the glass
// state itself is tested in test_packing.cpp.
#include "app/studies/stability.hpp"
#include "tests/helpers.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

namespace trayseg::stability {
namespace {

TEST(Stability, HardCasesMeetTheirExpectations) {
  Options o;
  o.quick = true;
  o.progress = false;
  o.only = "impact-200,squeeze-wall,seam-corners,dt-,box2d-coarse-dt,overlap-input,mid-run";
  const std::vector<Row> rows = run_cases(o);
  ASSERT_EQ(rows.size(), 19u);
  std::map<std::string, const Row*> by;
  for (const auto& r : rows) {
    std::printf("measured: %s %s (%s): %s, t %.4g s, max overlap %.4g D (bound %.4g), E_max/E0 %.3g\n",
                r.case_name.c_str(), r.backend.c_str(), r.setting.c_str(), r.status.c_str(), r.t_end, r.max_overlap,
                r.overlap_bound, r.energy);
    EXPECT_TRUE(met(r)) << r.case_name << " " << r.backend << " " << r.setting << ": " << r.status << " (expected "
                        << r.expect << "): " << r.message;
    by[r.case_name + " " + r.backend + " " + r.setting] = &r;
  }
  // Runs that ran within their bounds stayed inside them.
  for (const auto& r : rows)
    if (r.status == "ok") {
      EXPECT_LE(r.max_overlap, r.overlap_bound) << r.case_name;
      EXPECT_LE(r.energy, kEnergyBound) << r.case_name;
      EXPECT_GT(r.steps, 0u) << r.case_name;
    }
  // The reference's 200 cm/s impacts overlap as the law says (big onto the
  // wall: v sqrt(M / k_n) = 0.447 D undamped), not less: the contacts are soft.
  const Row* impact = by.at("impact-200 reference dt=6e-06");
  EXPECT_GT(impact->max_overlap, 0.3);
  // Too large a step for this density is stopped with the cause and the fix.
  const Row* coarse = by.at("dt-0.9-limit reference dt=0.00045926");
  EXPECT_EQ(coarse->status, "stopped");
  EXPECT_NE(coarse->message.find("likely cause: dt too large for this density"), std::string::npos) << coarse->message;
  EXPECT_NE(coarse->message.find("try run.dt ="), std::string::npos) << coarse->message;
  // Box2D too coarse for 200 cm/s impacts is stopped with the cause and the fix.
  const Row* box = by.at("impact-200 box2d box2d dt=0.004 it=8 sub=1");
  EXPECT_EQ(box->status, "stopped");
  EXPECT_NE(box->message.find("too coarse"), std::string::npos) << box->message;
  // A step that does not resolve the drive (1e-2 s: 8.3 steps per period) is refused.
  const Row* drive = by.at("box2d-coarse-dt box2d box2d dt=1e-2");
  EXPECT_EQ(drive->status, "refused");
  EXPECT_NE(drive->message.find("does not resolve the drive"), std::string::npos) << drive->message;
  EXPECT_NE(by.at("dt-above-limit reference dt=0.000561318")->message.find("above the stability limit"),
            std::string::npos);
  EXPECT_NE(by.at("overlap-input-0.6 reference dt=6e-06")->message.find("overlaps disc 1"), std::string::npos);
  // Half the limit runs: the single-contact limit is not the dense state's.
  EXPECT_EQ(by.at("dt-0.5-limit reference dt=0.000255145")->status, "ok");
}

// A case the guard stops records the message `trayseg run` gives for the
// same scenario at the same setting: the driver's, word for word. The run
// samples its series at the case's check interval (1 ms), so that both
// check the same steps; the case stops at step 70 of dt = 0.9 x the limit.
TEST(Stability, StoppedCaseRecordsTheMessageOfRun) {
  namespace fs = std::filesystem;
  Options o;
  o.quick = true;
  o.progress = false;
  o.only = "dt-0.9-limit";
  const std::vector<Row> rows = run_cases(o);
  ASSERT_EQ(rows.size(), 1u);
  const Row& row = rows[0];
  ASSERT_EQ(row.status, "stopped") << row.message;
  ASSERT_EQ(row.setting.rfind("dt=", 0), 0u) << row.setting;
  // The case's scenario (stability.cpp: the stripes point), as a file.
  const fs::path dir = test::empty_dir("stability_run");
  std::ofstream(dir / "case.toml") << "[species.big]\narea_fraction = 0.30\n[species.small]\narea_fraction = 0.34\n";
  EXPECT_EQ(test::run_trayseg("run " + (dir / "case.toml").string() + " --set run.dt=" + row.setting.substr(3) +
                                  " --set run.duration=0.4 --set run.series_interval=0.001" +
                                  " --threads 1 --no-video --no-progress --out " + (dir / "run").string(),
                              test::kDiscardOutput),
            1);
  std::ifstream f(dir / "run" / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["status"], "failed");
  EXPECT_EQ(j["failure_details"]["step"], row.steps);
  EXPECT_EQ(std::string(j["failure"]), row.message);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace trayseg::stability
