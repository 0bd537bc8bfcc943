// Scenario files: every bad input is refused with a message that names the
// key and what is allowed. (The run command's refusals, exit 2 and nothing
// written: tests/app/cli/test_run.cpp.)
#include "app/setup/initial_state.hpp"
#include "app/io/scenario.hpp"
#include "tests/helpers.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace trayseg {
namespace {

const std::string& kBase = test::kBaseScenario;

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    parse_scenario(text, "bad.toml", sets);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, DefaultsAreThePapers) {
  const Scenario s = parse_scenario(kBase, "ok.toml", {});
  EXPECT_EQ(s.dt, 6e-6);
  EXPECT_EQ(s.kn, 2e5);
  EXPECT_EQ(s.restitution, 0.8);
  EXPECT_EQ(s.Gamma, 0.2);
  EXPECT_EQ(s.amplitude, 1.2);
  EXPECT_EQ(s.frequency, 12.0);
  EXPECT_EQ(s.big.mass, 1.0);
  EXPECT_EQ(s.small.mass, 0.03);
  EXPECT_EQ(s.big.drag, 0.28);
  EXPECT_EQ(s.small.drag, 0.34);
  EXPECT_EQ(s.small.diameter, 0.7);
  EXPECT_EQ(s.small.diameter_sd, 0.119);
  EXPECT_EQ(species_count(s.big, s.Lx, s.Ly), 306);
  EXPECT_EQ(species_count(s.small, s.Lx, s.Ly), 687);
  EXPECT_EQ(species_count(s.big, 320, 20), 2445);
  EXPECT_EQ(species_count(s.small, 320, 20), 5495);
}

// A resolved scenario without its header comments (source, overrides).
std::string body(const std::string& toml) { return toml.substr(toml.find("# Units:")); }

TEST(Scenario, ResolvedTomlReadsBackTheSame) {
  const Scenario s = parse_scenario(kBase, "ok.toml", {"run.seed=42", "run.dt=1e-5"});
  const Scenario t = parse_scenario(s.to_toml(), "resolved.toml", {});
  EXPECT_EQ(body(t.to_toml()), body(s.to_toml()));
  EXPECT_EQ(t.seed, 42u);
  EXPECT_EQ(t.dt, 1e-5);
}

// The resolved scenario records the --set overrides that made it, in a
// comment line at the top (the values themselves are in the tables), also
// when an override holds a newline.
TEST(Scenario, ResolvedTomlRecordsTheOverrides) {
  const Scenario s = parse_scenario(kBase, "ok.toml", {"run.seed=42", "tray.Lx=41"});
  EXPECT_EQ(s.overrides, (std::vector<std::string>{"run.seed=42", "tray.Lx=41"}));
  const std::string toml = s.to_toml();
  const std::size_t line2 = toml.find('\n') + 1;
  EXPECT_EQ(toml.substr(line2, toml.find('\n', line2) - line2),
            "# Overrides applied (their values are filled in below): --set run.seed=42 --set tray.Lx=41");
  EXPECT_EQ(parse_scenario(kBase, "ok.toml", {}).to_toml().find("Overrides"), std::string::npos);
  const Scenario odd = parse_scenario(kBase, "ok.toml", {"video.color=\"speed\"\n[x]"});
  const std::string odd_toml = odd.to_toml();
  EXPECT_NE(odd_toml.find("--set video.color=\"speed\"\\n[x]\n"), std::string::npos) << odd_toml;
  EXPECT_EQ(body(parse_scenario(odd_toml, "resolved.toml", {}).to_toml()), body(odd_toml));
}

// Numbers in the resolved scenario are exact_number's shortest round trip
// (app/util/format.hpp), in a form TOML reads as a float: "40.0", not "40".
TEST(Scenario, ResolvedNumbersAreShortestExactTomlFloats) {
  const Scenario s = parse_scenario(kBase, "ok.toml",
                                    {"contact.kn=2e5", "tray.Lx=40", "run.dt=6e-6", "noise.Gamma=0.30000000000000004",
                                     "species.big.mass=1e16", "species.small.mass=5e-324"});
  const std::string toml = s.to_toml();
  for (const char* line : {"\nkn = 2e5  #", "\nLx = 40.0  #", "\ndt = 6e-6  #", "\nGamma = 0.30000000000000004  #",
                           "\nmass = 1e16  #", "\nmass = 5e-324  #"})
    EXPECT_NE(toml.find(line), std::string::npos) << line << " not in\n" << toml;
  const Scenario t = parse_scenario(toml, "resolved.toml", {});
  EXPECT_EQ(t.kn, 2e5);
  EXPECT_EQ(t.Gamma, 0.30000000000000004);
  EXPECT_EQ(t.small.mass, 5e-324);
}

TEST(Scenario, SetOverridesWithTypes) {
  const Scenario s = parse_scenario(kBase, "ok.toml",
                                    {"run.backend=reference", "tray.amplitude=0", "species.small.count=10"});
  EXPECT_EQ(s.amplitude, 0.0);
  EXPECT_EQ(*s.small.count, 10);
  EXPECT_FALSE(s.small.area_fraction.has_value());
}

struct Bad {
  std::string text;
  std::vector<std::string> sets;
  std::vector<std::string> must_mention;
};

void PrintTo(const Bad& b, std::ostream* os) {
  *os << "text of " << b.text.size() << " chars";
  for (const auto& x : b.sets) *os << " --set " << x;
}

class BadInput : public ::testing::TestWithParam<Bad> {};

TEST_P(BadInput, RefusedWithClearMessage) {
  const Bad& b = GetParam();
  const std::string msg = error_of(b.text, b.sets);
  ASSERT_FALSE(msg.empty()) << "accepted: " << b.text;
  for (const auto& word : b.must_mention) EXPECT_NE(msg.find(word), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadInput,
    ::testing::Values(
        Bad{kBase + "[tray]\nLz = 3.0\n", {}, {"bad.toml", "unknown key 'tray.Lz'", "tray.Lx"}},
        Bad{kBase + "[trays]\nLx = 3.0\n", {}, {"unknown table [trays]"}},
        Bad{kBase, {"run.dt=fast"}, {"--set run.dt=fast", "run.dt", "must be a number"}},
        Bad{kBase, {"run.dt=-1e-6"}, {"run.dt", "must be > 0", "(s)"}},
        Bad{kBase, {"run.duration=0"}, {"run.duration", "must be > 0"}},
        Bad{kBase, {"tray.Ly=0"}, {"tray.Ly", "must be > 0", "cm"}},
        Bad{kBase, {"contact.restitution=1.5"}, {"contact.restitution", "(0, 1]"}},
        Bad{kBase, {"run.seed=1.5"}, {"run.seed", "integer"}},
        Bad{kBase, {"run.backend=lammps"}, {"run.backend", "\"reference\", \"box2d\""}},
        Bad{kBase, {"init.kind=grid"}, {"init.kind", "\"mixed\", \"layers\", \"file\""}},
        Bad{kBase, {"run.dtt=1"}, {"--set run.dtt=1", "unknown key", "run.dt"}},
        Bad{kBase, {"species.big.area_fraction=0.6"}, {"total area fraction", "0.88"}},
        Bad{kBase, {"init.kind=layers", "species.small.area_fraction=0.46"}, {"layers", "0.92", "0.88"}},
        Bad{kBase, {"run.dt=1e-3"}, {"run.dt", "stability limit", "small-small"}},
        // The file's area fractions are allowed with a dump (checked against
        // it when it is read: Sweep.FromContinuesEachPointFromItsLastFrame);
        // the dump itself is not optional.
        Bad{kBase, {"init.kind=file"}, {"init.file", "required with init.kind"}},
        Bad{"[init]\nkind = \"file\"\nfile = \"/no/such/dump\"\n", {}, {"init.file", "no such dump file or run folder; tried /no/such/dump"}},
        Bad{"[species.big]\narea_fraction = 0.3\ncount = 5\n[species.small]\ncount = 3\n", {},
            {"species.big", "exactly one of area_fraction or count"}},
        Bad{kBase, {"species.small.diameter_sd=0.3"}, {"diameter_sd", "diameter / 3"}},
        Bad{kBase, {"run.dump_interval=1e-7"}, {"run.dump_interval", "at least run.dt"}},
        // A time step that cannot make sense is refused, and blamed, first.
        Bad{kBase, {"run.dt=1e-300"}, {"key 'run.dt' = 1e-300: run.duration = 1.0 s is 1e300 steps", "at most 1e12"}},
        Bad{kBase, {"tray.frequency=1e9"}, {"key 'run.dt' = 6e-6: does not resolve the drive", "at least 20",
                                            "run.dt <= 5e-11 s"}},
        Bad{kBase, {"run.dt=1e3"}, {"key 'run.dt' = 1000.0: above the stability limit"}},
        Bad{kBase, {"run.backend=box2d", "box2d.dt=1"}, {"key 'box2d.dt' = 1.0: does not resolve the drive",
                                                         "box2d.dt <= 0.004166 s"}},
        Bad{kBase, {"run.backend=box2d", "tray.frequency=60"},
            {"key 'box2d.dt' = 0 (the automatic Box2D step, 0.001 s", "does not resolve the drive"}},
        Bad{kBase, {"run.backend=box2d", "box2d.dt=1e-300"}, {"key 'box2d.dt' = 1e-300", "at most 1e12"}},
        // Intervals and snapshot times beyond any step count (their steps_of aborted the run).
        Bad{kBase, {"run.dump_interval=1e300"}, {"key 'run.dump_interval' = 1e300", "steps of run.dt", "at most 1e12"}},
        Bad{kBase, {"run.series_interval=1e300"}, {"key 'run.series_interval' = 1e300", "at most 1e12"}},
        Bad{kBase, {"video.speedup=1e300", "video.fps=1e-300"}, {"video.speedup", "at most 1e12"}},
        Bad{kBase, {"video.snapshots=[1e300]"}, {"key 'video.snapshots': 1e300 s", "at most 1e12"}},
        Bad{"[run\n", {}, {"bad.toml:1"}},
        // A wrong type in a file names its line, as an unknown key does.
        Bad{"[run]\nduration = 'long'\n", {}, {"bad.toml:2: key 'run.duration' = 'long'", "must be a number"}},
        Bad{kBase + "[tray]\nLx = -4.0\n", {}, {"bad.toml:9: key 'tray.Lx' = -4.0", "must be > 0"}},
        Bad{"[run]\ndt = { a = 1 }\n", {}, {"bad.toml:2: key 'run.dt'", "must be a number"}},
        // A value where a table belongs: "must be a table", not "unknown key".
        Bad{"tray = 5\n", {}, {"bad.toml:1: key 'tray' = 5: must be a table ([tray], with keys tray.Lx,"}},
        Bad{"[species]\nbig = true\n", {}, {"bad.toml:2: key 'species.big' = true: must be a table"}},
        Bad{kBase, {"tray=5"}, {"--set tray=5: 'tray' is a table; set one of its keys: tray.Lx"}},
        Bad{"foo = 1\n", {}, {"bad.toml:1: unknown key 'foo'; a scenario has the tables [run], [tray]"}}));

// Bad input of the table's kind must not be called an unknown key nor list
// every key of the schema.
TEST(Scenario, ValueWhereATableBelongsIsNotAnUnknownKey) {
  const std::string msg = error_of("tray = 5\n");
  EXPECT_EQ(msg.find("unknown key"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("run.duration"), std::string::npos) << msg;
}

// Keys not given take the paper's values: an empty scenario is the stripes
// point (0.30 big, 0.34 small, as scenarios/stripes.toml), and its resolved
// scenario says so.
TEST(Scenario, EmptyScenarioIsTheStripesPoint) {
  const Scenario s = parse_scenario("", "empty.toml", {});
  ASSERT_TRUE(s.big.area_fraction && s.small.area_fraction);
  EXPECT_EQ(*s.big.area_fraction, 0.30);
  EXPECT_EQ(*s.small.area_fraction, 0.34);
  EXPECT_EQ(species_count(s.big, s.Lx, s.Ly), 306);
  EXPECT_EQ(species_count(s.small, s.Lx, s.Ly), 687);
  const Scenario t = parse_scenario(s.to_toml(), "resolved.toml", {});
  EXPECT_EQ(*t.big.area_fraction, 0.30);
  // A count given for one species leaves the other at its default.
  const Scenario c = parse_scenario("", "empty.toml", {"species.big.count=5"});
  EXPECT_EQ(*c.big.count, 5);
  EXPECT_FALSE(c.big.area_fraction.has_value());
  EXPECT_EQ(*c.small.area_fraction, 0.34);
  // Neither with a dump: the dump gives the discs.
  const Scenario f = parse_scenario("[init]\nkind = \"file\"\nfile = \"x\"\n", "f.toml", {}, nullptr, false);
  EXPECT_FALSE(f.big.area_fraction || f.big.count || f.small.area_fraction || f.small.count);
}

TEST(Scenario, CoarseStepWarns) {
  std::vector<std::string> warnings;
  parse_scenario(kBase, "ok.toml", {"run.dt=1e-4"}, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("t_c/20"), std::string::npos);
  warnings.clear();
  parse_scenario(kBase, "ok.toml", {}, &warnings);
  EXPECT_TRUE(warnings.empty());
}

// Sampling of a driven scene (12 Hz): series rows one drive period apart
// unless given, video frames a whole number of periods apart, and a warning
// for an interval that is not a whole number of periods. Undriven: 0.1 s.
TEST(Scenario, SamplingFollowsTheDrive) {
  std::vector<std::string> warnings;
  const Scenario s = parse_scenario(kBase, "ok.toml", {}, &warnings);
  EXPECT_EQ(s.series_interval, 1.0 / 12);
  EXPECT_TRUE(s.video_whole_periods);
  EXPECT_DOUBLE_EQ(s.video_frame_interval(), 2.0 / 12);  // 5 / 25 = 0.2 s = 2.4 periods -> 2
  EXPECT_TRUE(warnings.empty());
  // The resolved scenario holds the resolved numbers and reads back to them.
  const Scenario again = parse_scenario(s.to_toml(), "resolved.toml", {"tray.frequency=5"});
  EXPECT_EQ(again.series_interval, 1.0 / 12);
  EXPECT_EQ(parse_scenario(kBase, "ok.toml", {"tray.amplitude=0"}).series_interval, 0.1);
  EXPECT_EQ(parse_scenario(kBase, "ok.toml", {"tray.frequency=0"}).series_interval, 0.1);
  EXPECT_EQ(parse_scenario(kBase, "ok.toml", {"tray.frequency=5"}).series_interval, 0.2);
  EXPECT_EQ(parse_scenario(kBase, "ok.toml", {"run.series_interval=0.5"}).series_interval, 0.5);
  // Frames: at least one period; not rounded when asked not to or undriven.
  EXPECT_DOUBLE_EQ(parse_scenario(kBase, "ok.toml", {"video.speedup=0.5"}).video_frame_interval(), 1.0 / 12);
  EXPECT_DOUBLE_EQ(parse_scenario(kBase, "ok.toml", {"video.whole_periods=false"}).video_frame_interval(), 0.2);
  EXPECT_DOUBLE_EQ(parse_scenario(kBase, "ok.toml", {"tray.amplitude=0"}).video_frame_interval(), 0.2);
  EXPECT_NE(s.to_toml().find("\nwhole_periods = true  #"), std::string::npos);
  // 0.1 s is 1.2 periods: the phases cycle every 5 rows.
  warnings.clear();
  parse_scenario(kBase, "ok.toml", {"run.series_interval=0.1", "run.dump_interval=0.5"}, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].rfind("run.series_interval = 0.1 s is 1.2 drive periods", 0), 0u) << warnings[0];
  EXPECT_NE(warnings[0].find("every 5 samples"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("run.series_interval = 0.08333333333333333 (1 period)"), std::string::npos)
      << warnings[0];
  warnings.clear();
  parse_scenario(kBase, "ok.toml", {"run.dump_interval=0.3"}, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].rfind("run.dump_interval = 0.3 s is 3.6 drive periods", 0), 0u) << warnings[0];
  // A whole number of samples per period, or no drive: no warning.
  warnings.clear();
  parse_scenario(kBase, "ok.toml", {"run.series_interval=0.041666666666666664"}, &warnings);
  parse_scenario(kBase, "ok.toml", {"run.series_interval=0.1", "tray.amplitude=0"}, &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings[0];
}

TEST(Scenario, AFolderIsNotAScenarioFile) {
  const std::string dir = ::testing::TempDir();
  try {
    load_scenario(dir, {});
    FAIL() << "a folder was read as a scenario";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(": is a folder, not a scenario file"), std::string::npos) << e.what();
  }
}

// Keys valid one by one but not together: the message names the --set in
// play, not only the file (whose own value is fine).
TEST(Scenario, CombinationErrorNamesTheOverrides) {
  const std::string& file = test::kStripes;
  try {
    load_scenario(file, {"tray.Ly=0.5"});
    FAIL() << "a tray narrower than two discs was accepted";
  } catch (const ScenarioCombinationError& e) {
    EXPECT_NE(std::string(e.what()).find(file + " with --set tray.Ly=0.5: key 'tray.Ly' = 0.5"), std::string::npos)
        << e.what();
  }
  // A value wrong on its own is not a combination error.
  try {
    load_scenario(file, {"tray.Ly=abc"});
    FAIL() << "a string was read as a number";
  } catch (const ScenarioCombinationError& e) {
    FAIL() << "a typo taken for a combination: " << e.what();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("--set tray.Ly=abc"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace trayseg

namespace trayseg {
namespace {

// A dump of one big disc on a 40 x 20 cm tray.
const std::string kOneDiscDump = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp ff pp\n"
                                 "0 40\n0 20\n-0.5 0.5\nITEM: ATOMS id type radius x y vx vy\n1 1 0.5 3 4 0 0\n";

// A relative init.file is looked up in the scenario file's folder first,
// then in the working directory; the resolved scenario holds the absolute
// path found, and a refusal names every path tried.
TEST(Scenario, RelativeInitFileIsFoundFromTheScenariosFolderThenTheWorkingDirectory) {
  namespace fs = std::filesystem;
  const fs::path dir = test::fresh_dir("init_file");
  fs::create_directories(dir / "scen");
  fs::create_directories(dir / "runs" / "r");
  std::ofstream(dir / "scen" / "d.lammpstrj") << kOneDiscDump;
  std::ofstream(dir / "runs" / "r" / "dump.lammpstrj") << kOneDiscDump;
  std::ofstream(dir / "scen" / "beside.toml") << "[init]\nkind = \"file\"\nfile = \"d.lammpstrj\"\n";
  std::ofstream(dir / "scen" / "root.toml") << "[init]\nkind = \"file\"\nfile = \"runs/r\"\n";
  std::ofstream(dir / "scen" / "none.toml") << "[init]\nkind = \"file\"\nfile = \"runs/none\"\n";
  const fs::path cwd = fs::current_path();
  // From elsewhere: the file beside the scenario.
  fs::current_path(fs::temp_directory_path());
  EXPECT_EQ(load_scenario((dir / "scen" / "beside.toml").string(), {}).init_file,
            (dir / "scen" / "d.lammpstrj").string());
  // From the project root, a path relative to it (as the shipped scenarios' runs/stripes).
  fs::current_path(dir);
  const Scenario root = load_scenario("scen/root.toml", {});
  EXPECT_EQ(root.init_file, (dir / "runs" / "r").string());
  EXPECT_EQ(parse_scenario(root.to_toml(), "/elsewhere/scenario.toml", {}).init_file, root.init_file);
  try {
    load_scenario("scen/none.toml", {});
    ADD_FAILURE() << "a missing init.file was accepted";
  } catch (const ScenarioError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("scen/runs/none (relative to the scenario's folder)"), std::string::npos) << msg;
    EXPECT_NE(msg.find(" and runs/none (relative to the working directory " + dir.string() + ")"), std::string::npos)
        << msg;
  }
  fs::current_path(cwd);
  fs::remove_all(dir);
}

// Every scenario file of the repository loads; the continuations read a dump.
TEST(ScenarioFiles, AllLoad) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(TRAYSEG_SOURCE_DIR) / "scenarios";
  const fs::path dump = test::temp_path("scenarios_test.lammpstrj");
  std::ofstream(dump) << kOneDiscDump;
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".toml") continue;
    ++n;
    std::vector<std::string> sets;
    const std::string text = test::read_text(e.path());
    if (text.find("kind = \"file\"") != std::string::npos) sets.push_back("init.file=" + dump.string());
    EXPECT_NO_THROW(load_scenario(e.path().string(), sets)) << e.path();
  }
  EXPECT_GE(n, 6);
  fs::remove(dump);
}

}  // namespace
}  // namespace trayseg
