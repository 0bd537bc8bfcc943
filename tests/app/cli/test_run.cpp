// `trayseg run` on the command line: bad input exits 2 and writes nothing;
// the output folder is refused before any work when it cannot be made, named
// as the user gave it, and --force rewrites it without stale outputs.
#include "app/io/output_folder.hpp"
#include "app/io/scenario.hpp"
#include "tests/helpers.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace trayseg {
namespace {

using test::empty_dir;
using test::fresh_dir;
using test::kBaseScenario;
using test::kStripes;
using test::run_trayseg;

TEST(ScenarioCli, BadInputExitsTwoAndWritesNothing) {
  namespace fs = std::filesystem;
  const fs::path dir = empty_dir("cli_test");
  {
    std::ofstream(dir / "bad.toml") << kBaseScenario << "[noise]\nGama = 0.2\n";
  }
  const fs::path out = dir / "out";
  EXPECT_EQ(run_trayseg("run " + (dir / "bad.toml").string() + " --out " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run_trayseg("run " + (dir / "missing.toml").string() + " --out " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run_trayseg("run " + kStripes + " --set run.dt=1 --out " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run_trayseg("run --no-such-flag"), 2);
  fs::remove_all(dir);
}

// An --out that cannot be made is refused before any work, and the check
// leaves no folder behind; one that can be made is made by the run only.
TEST(ScenarioCli, OutputFolderThatCannotBeMadeIsRefused) {
  namespace fs = std::filesystem;
  const fs::path dir = empty_dir("cli_out");
  std::ofstream(dir / "afile") << "x";
  const std::string scen = kStripes + " --set run.duration=0.01 --no-progress";
  EXPECT_EQ(run_trayseg("run " + scen + " --out " + (dir / "afile" / "sub").string()), 2);
  EXPECT_EQ(run_trayseg("stability --only nosuchcase --out " + (dir / "st").string()), 2);
  EXPECT_FALSE(fs::exists(dir / "st"));
  // A folder two levels down that can be made: the run makes it.
  EXPECT_EQ(run_trayseg("run " + scen + " --no-video --out " + (dir / "a" / "b").string()), 0);
  EXPECT_TRUE(fs::is_regular_file(dir / "a" / "b" / "summary.json"));
  fs::remove_all(dir);
}

// A refusal of the output folder names it as the user knows it: the --out
// they gave, or the command's default folder when they gave none.
TEST(ScenarioCli, RefusedOutputFolderIsNamedAsGiven) {
  namespace fs = std::filesystem;
  const fs::path dir = empty_dir("out_named");
  std::ofstream(dir / "x") << "x";
  auto message = [&](const fs::path& out, bool given) {
    try {
      check_output_folder(out, false, given);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(dir, true).rfind("--out " + dir.string() + ": exists", 0), 0u) << message(dir, true);
  const std::string def = message(dir, false);
  EXPECT_EQ(def.rfind("the default output folder " + dir.string() + ": exists", 0), 0u) << def;
  EXPECT_NE(def.find("choose another with --out"), std::string::npos) << def;
  EXPECT_EQ(message(dir / "x" / "sub", false).rfind("the default output folder ", 0), 0u);
  EXPECT_EQ(message(dir / "x", false).rfind("the default output folder ", 0), 0u);
  // load_for_output passes it on.
  try {
    load_for_output(kStripes, {}, dir, false, false);
    FAIL() << "a non-empty folder was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("the default output folder ", 0), 0u) << e.what();
  }
  fs::remove_all(dir);
}

// --force rewrites a folder: what an earlier run (or a render or analysis of
// it) left that this run does not write again is removed, so a stale video
// or snapshot is not taken for this run's. A render never writes over the
// run's own video nor outside the folder.
TEST(ScenarioCli, ForceRemovesStaleOutputsAndRenderKeepsTheRunsVideo) {
  namespace fs = std::filesystem;
  const fs::path out = fresh_dir("cli_force");
  const std::string scen = kStripes + " --set run.duration=0.4 --set run.dump_interval=0.2 --no-progress";
  ASSERT_EQ(run_trayseg("run " + scen + " --out " + out.string()), 0);
  ASSERT_TRUE(fs::is_regular_file(out / "video.mp4"));
  const auto video_size = fs::file_size(out / "video.mp4");
  for (const std::string& name : {std::string("video.mp4"), std::string("video_part2.mp4"), std::string("../x.mp4"),
                                  std::string("sub/x.mp4"), std::string("x.avi")})
    EXPECT_EQ(run_trayseg("render " + out.string() + " --video " + name), 2) << name;
  EXPECT_EQ(fs::file_size(out / "video.mp4"), video_size);
  EXPECT_FALSE(fs::exists(out.parent_path() / "x.mp4"));
  ASSERT_EQ(run_trayseg("render " + out.string()), 0);
  EXPECT_TRUE(fs::is_regular_file(out / "render.mp4"));
  EXPECT_TRUE(fs::is_regular_file(out / "last_frame.png"));
  std::ofstream(out / "snapshot_5s.png") << "stale";
  std::ofstream(out / "analysis.csv") << "stale";
  std::ofstream(out / "notes.txt") << "the user's own";
  ASSERT_EQ(run_trayseg("run " + scen + " --no-video --force --out " + out.string()), 0);
  for (const char* f : {"video.mp4", "render.mp4", "last_frame.png", "snapshot_5s.png", "analysis.csv"})
    EXPECT_FALSE(fs::exists(out / f)) << f;
  EXPECT_TRUE(fs::is_regular_file(out / "notes.txt"));  // not a run's file: kept
  EXPECT_TRUE(fs::is_regular_file(out / "summary.json"));
  // A render needs the run's dump.
  fs::remove(out / "dump.lammpstrj");
  EXPECT_EQ(run_trayseg("render " + out.string()), 2);
  fs::remove_all(out);
}

TEST(ScenarioCli, ShortRunWritesEveryOutput) {
  namespace fs = std::filesystem;
  const fs::path out = fresh_dir("cli_run");
  ASSERT_EQ(run_trayseg("run " + kStripes + " --set run.duration=0.01 --set run.dump_interval=0.005 "
                        "--set run.series_interval=0.005 --no-progress --out " + out.string()),
            0);
  for (const char* f : {"scenario.toml", "dump.lammpstrj", "series.csv", "summary.json"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  // The resolved scenario runs again as it is.
  const Scenario again = load_scenario((out / "scenario.toml").string(), {});
  EXPECT_EQ(again.duration, 0.01);
  // A second run into the same folder is refused.
  EXPECT_EQ(run_trayseg("run " + kStripes + " --out " + out.string()), 2);
  fs::remove_all(out);
}

}  // namespace
}  // namespace trayseg
