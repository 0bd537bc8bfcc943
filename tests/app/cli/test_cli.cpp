// The command line (app/cli/): subcommand names and suggestions, the
// version, refused empty options, and the exit codes of the binary.
#include "app/cli/parse.hpp"
#include "app/cli/version.hpp"
#include "app/io/checkpoint.hpp"
#include "app/io/summary.hpp"
#include "tests/helpers.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <new>
#include <stdexcept>
#include <utility>
#include <string>
#include <thread>
#include <vector>

namespace trayseg::cli {
namespace {

namespace fs = std::filesystem;

struct Output {
  int code = -1;    // exit code (-1: killed by a signal)
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs the binary with `args` in `cwd`, capturing stdout and stderr.
Output run_binary(const std::string& args, const fs::path& cwd = fs::temp_directory_path()) {
  const fs::path err = test::temp_path("cli_err");
  const std::string cmd =
      "cd '" + cwd.string() + "' && " + std::string(TRAYSEG_BINARY) + " " + args + " 2>'" + err.string() + "'";
  Output o;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return o;
  std::array<char, 4096> buf;
  for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), p)) > 0;) o.out.append(buf.data(), n);
  const int rc = pclose(p);
  o.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  o.err = test::read_text(err);
  fs::remove(err);
  return o;
}

const std::vector<std::string> kNames = {"run",        "render",    "resume",  "bench",    "compare",  "export-lammps",
                                         "depletion",  "sweep",     "analyze", "accuracy", "stability"};

TEST(Cli, EditDistanceCountsSwapsAsOne) {
  EXPECT_EQ(edit_distance("run", "run"), 0u);
  EXPECT_EQ(edit_distance("rnu", "run"), 1u);      // a swap of neighbours
  EXPECT_EQ(edit_distance("anlyze", "analyze"), 1u);
  EXPECT_EQ(edit_distance("", "sweep"), 5u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("ca", "abc"), 3u);       // optimal string alignment, not Damerau: 3, not 2
}

TEST(Cli, NearestNameWithinTheLimit) {
  EXPECT_EQ(nearest_name("rnu", kNames), "run");
  EXPECT_EQ(nearest_name("resum", kNames), "resume");
  EXPECT_EQ(nearest_name("stabilty", kNames), "stability");
  EXPECT_EQ(nearest_name("export-lamps", kNames), "export-lammps");
  EXPECT_EQ(nearest_name("xyz", kNames), "");
  EXPECT_EQ(nearest_name("simulate", kNames), "");
}

// The message is the subject here: it names the nearest subcommand and all of them.
TEST(Cli, MisspeltSubcommandNamesTheNearestAndExitsTwo) {
  const Output o = run_binary("rnu scenarios/stripes.toml");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("did you mean run?"), std::string::npos) << o.err;
  for (const auto& n : kNames) EXPECT_NE(o.err.find(n), std::string::npos) << n << " in " << o.err;
  const Output none = run_binary("");
  EXPECT_EQ(none.code, 2);
  for (const auto& n : kNames) EXPECT_NE(none.err.find(n), std::string::npos) << n << " in " << none.err;
  EXPECT_EQ(run_binary("xyz").err.find("did you mean"), std::string::npos);
  EXPECT_EQ(run_binary("--help").code, 0);
  EXPECT_EQ(run_binary("run").code, 2);  // a subcommand without its scenario: CLI11's own message
}

// --version: the project's version on the first line, then each library's.
TEST(Cli, VersionNamesTheProgramAndItsLibraries) {
  const Output o = run_binary("--version");
  EXPECT_EQ(o.code, 0);
  EXPECT_EQ(o.out, version_text() + "\n");
  EXPECT_EQ(o.out.substr(0, o.out.find('\n')), std::string("trayseg ") + trayseg_version());
  for (const auto& [name, version] : library_versions())
    EXPECT_NE(o.out.find("\n  " + name + " " + version + "\n"), std::string::npos) << name;
}

// --out "" is refused by every subcommand that has --out (it used to mean
// "not given", the default folder): exit 2, nothing written, the message
// names --out.
TEST(Cli, EmptyOutIsRefusedEverywhere) {
  const std::string& scen = test::kStripes;
  const std::vector<std::string> commands = {
      "run " + scen,       "compare " + scen, "export-lammps " + scen, "depletion " + scen,
      "sweep " + scen + " --grid run.seed=1,2", "analyze " + scen, "accuracy", "stability"};
  const fs::path cwd = test::temp_path("cli_out");
  for (const auto& c : commands) {
    fs::remove_all(cwd);
    fs::create_directories(cwd);
    const Output o = run_binary(c + " --out ''", cwd);
    EXPECT_EQ(o.code, 2) << c;
    EXPECT_EQ(o.err.rfind("--out: ", 0), 0u) << c << ": " << o.err;
    EXPECT_TRUE(fs::is_empty(cwd)) << c;
  }
  fs::remove_all(cwd);
}

// An exception a command lets through ends with exit 1 and a message, not
// an abort (exit 134).
TEST(Cli, EscapedExceptionsExitOne) {
  auto ends = [](std::function<int()> f) {
    testing::internal::CaptureStderr();
    const int code = run_subcommand(Subcommand{nullptr, std::move(f)});
    return std::make_pair(code, testing::internal::GetCapturedStderr());
  };
  const auto oom = ends([]() -> int { throw std::bad_alloc(); });
  EXPECT_EQ(oom.first, 1);
  EXPECT_EQ(oom.second.rfind("error: out of memory", 0), 0u) << oom.second;
  const auto other = ends([]() -> int { throw std::runtime_error("disk full"); });
  EXPECT_EQ(other.first, 1);
  EXPECT_EQ(other.second, "error: disk full\n");
  EXPECT_EQ(ends([]() -> int { throw 42; }).first, 1);
  EXPECT_EQ(ends([] { return 2; }).first, 2);
  // Through the binary: sweep's output folder below a regular file (its
  // create_directories throws; the binary aborted with 134 before).
  const fs::path file = test::temp_path("cli_file");
  std::ofstream(file) << "x";
  const Output o =
      run_binary("sweep " + test::kStripes + " --grid run.seed=1 --no-progress --out " + (file / "sub").string());
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_EQ(o.err.rfind("error: ", 0), 0u) << o.err;
  fs::remove(file);
}

// An exception that escapes a worker thread reaches std::terminate, which
// aborted (exit 134, no word): it now says what it was and exits 1.
TEST(CliDeathTest, ExceptionInAWorkerThreadExitsOneWithItsMessage) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(run_subcommand(Subcommand{nullptr,
                                        [] {
                                          std::thread t([] { throw std::runtime_error("boom in a worker"); });
                                          t.join();
                                          return 0;
                                        }}),
              testing::ExitedWithCode(1), "error: boom in a worker \\(in a worker thread");
}

}  // namespace
}  // namespace trayseg::cli
