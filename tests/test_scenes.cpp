// The scene commands: `trayseg depletion` (Fig. 2) and `trayseg sweep`
// (Fig. 1), on small inputs, through the binary.
#include "app/studies/depletion.hpp"
#include "app/io/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace trayseg {
namespace {

namespace fs = std::filesystem;

int run_binary(const std::string& args) {
  const int rc = std::system((std::string(TRAYSEG_BINARY) + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("trayseg_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(f, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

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
  const std::string scen = std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/depletion.toml";
  ASSERT_EQ(run_binary("depletion " + scen + " --gaps 0,1.5 --equilibrate 0.5 --set run.duration=4 --threads 2 "
                       "--no-progress --out " + out.string()),
            0);
  const auto rows = read_csv(out / "depletion.csv");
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
  EXPECT_EQ(run_binary("depletion " + scen + " --gaps 0,1.5 --out " + out.string()), 2);
  EXPECT_EQ(run_binary("depletion " + scen + " --gaps 0,-1 --out " + fresh_dir("dep_bad").string()), 2);
  fs::remove_all(out);
}

}  // namespace
}  // namespace trayseg
