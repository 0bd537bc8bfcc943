// Reliability of `trayseg run` and `trayseg resume` (issue 8), through the
// binary: signals, checkpoints and resume, a killed run, refused
// checkpoints, the failure guard.
#include "app/io/checkpoint.hpp"
#include "tests/helpers.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

namespace trayseg::test {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The run every test starts from: stripes.toml with 130 discs (40 big, 90
// small) at dt 2e-5 s, outputs every 0.05 s (dump) and 0.01 s (series), one
// thread. A few seconds of wall time in Release.
std::vector<std::string> small_run(double duration, const std::string& backend = "reference") {
  std::vector<std::string> a = {"--set", "species.big.count=40", "--set", "species.small.count=90",
                                "--set", "run.duration=" + std::to_string(duration),
                                "--set", "run.dump_interval=0.05", "--set", "run.series_interval=0.01",
                                "--threads", "1", "--no-progress"};
  if (backend == "reference") {
    a.insert(a.end(), {"--set", "run.dt=2e-5"});
  } else {
    a.insert(a.end(), {"--set", "run.backend=" + backend, "--set", "box2d.dt=1e-3"});
  }
  return a;
}

// The binary as a child process, stderr to `log`.
class Child {
 public:
  Child(std::vector<std::string> args, const fs::path& log) {
    args.insert(args.begin(), TRAYSEG_BINARY);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string log_path = log.string();
    pid_ = ::fork();
    if (pid_ == 0) {
      const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int null = ::open("/dev/null", O_WRONLY);
      if (fd >= 0) ::dup2(fd, 2);
      if (null >= 0) ::dup2(null, 1);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !done_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  void signal(int sig) const { ::kill(pid_, sig); }
  // Exit code; -signal if killed by one; -1000 on timeout (then killed).
  int wait(double timeout_s = 600) {
    const auto t0 = Clock::now();
    for (;;) {
      int status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        done_ = true;
        if (WIFEXITED(status)) return WEXITSTATUS(status);
        if (WIFSIGNALED(status)) return -WTERMSIG(status);
        return -2000;
      }
      if (std::chrono::duration<double>(Clock::now() - t0).count() > timeout_s) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, nullptr, 0);
        done_ = true;
        return -1000;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  bool running() {
    int status = 0;
    return !done_ && ::waitpid(pid_, &status, WNOHANG) == 0;
  }

 private:
  pid_t pid_ = -1;
  bool done_ = false;
};

int run_binary(const std::vector<std::string>& args, const fs::path& log) {
  Child c(args, log);
  return c.wait();
}

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Polls `pred` every 2 ms while the child runs; false on timeout or exit.
bool wait_for(Child& c, const std::function<bool()>& pred, double timeout_s = 120) {
  const auto t0 = Clock::now();
  while (std::chrono::duration<double>(Clock::now() - t0).count() < timeout_s) {
    if (pred()) return true;
    if (!c.running()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

nlohmann::json summary(const fs::path& dir) { return nlohmann::json::parse(read_text(dir / "summary.json")); }

std::uintmax_t size_of(const fs::path& p) {
  std::error_code ec;
  const auto s = fs::file_size(p, ec);
  return ec ? 0 : s;
}

// Frames ffprobe decodes from a video, or -1 if it cannot read it.
long video_frames(const fs::path& p) {
  const std::string out = run_capture("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                                      "stream=nb_read_frames -of csv=p=0 '" + p.string() + "' 2>/dev/null");
  char* end = nullptr;
  const long n = std::strtol(out.c_str(), &end, 10);
  return end != out.c_str() ? n : -1;
}

// The latest checkpoint of a running run, or step 0 when there is none yet.
std::uint64_t checkpoint_step(const fs::path& dir) {
  try {
    return read_checkpoint(dir / kCheckpointFile).step;
  } catch (const std::exception&) {
    return 0;
  }
}

// SIGINT after about 1 s: the run finishes its chunk, writes a checkpoint,
// closes video.mp4 (ffprobe reads it), writes summary.json with
// "interrupted": true and exits 130. `trayseg resume` completes it: dump and
// series equal the uninterrupted run's byte for byte, and the two video
// parts hold the uninterrupted run's frames.
TEST(ReliabilityCli, SigintThenResumeEqualsAnUninterruptedRun) {
  const fs::path dir = empty_dir("sigint");
  // Long enough that the run is still going after the wait below on an idle
  // machine (500000 steps of 130 discs: about 0.7 s of wall time at the
  // SIMD step's 1e8 particle-steps/s).
  const auto args = small_run(10.0);
  const auto t0 = Clock::now();
  ASSERT_EQ(run_binary(with({"run", kStripes, "--out", (dir / "A").string()}, args), dir / "A.log"), 0)
      << read_text(dir / "A.log");
  const double whole_wall = std::chrono::duration<double>(Clock::now() - t0).count();

  Child b(with({"run", kStripes, "--out", (dir / "B").string()}, args), dir / "B.log");
  // At least two dump frames after the first (0.1 s of the run's 10 s).
  // Frames are counted, not seconds: the start (packing) takes longer under
  // the sanitizers, and the run itself can take less than a second.
  auto frames_written = [&] {
    const std::string d = read_text(dir / "B" / "dump.lammpstrj");
    std::size_t count = 0;
    for (std::size_t p = d.find("ITEM: TIMESTEP"); p != std::string::npos; p = d.find("ITEM: TIMESTEP", p + 1)) ++count;
    return count;
  };
  ASSERT_TRUE(wait_for(b, [&] { return frames_written() >= 3; })) << "the run ended before the signal; make it longer";
  b.signal(SIGINT);
  const auto t_sig = Clock::now();
  ASSERT_EQ(b.wait(), 130) << read_text(dir / "B.log");
  const double answer = std::chrono::duration<double>(Clock::now() - t_sig).count();
  const nlohmann::json sb = summary(dir / "B");
  EXPECT_EQ(sb["status"], "interrupted");
  EXPECT_EQ(sb["interrupted"], true);
  EXPECT_EQ(sb["signal"], "SIGINT");
  const std::uint64_t at = sb["steps"];
  EXPECT_GT(at, 0u);
  EXPECT_LT(at, 500000u);  // 10 s at dt 2e-5: stopped before the end
  EXPECT_TRUE(fs::exists(dir / "B" / kCheckpointFile));
  EXPECT_EQ(read_checkpoint(dir / "B" / kCheckpointFile).step, at);
  const long part1 = video_frames(dir / "B" / "video.mp4");
  EXPECT_GE(part1, 1) << "ffprobe cannot read the interrupted run's video.mp4";
  std::printf("measured: SIGINT answered in %.3f s (exit 130 at step %llu); uninterrupted run %.2f s of wall time\n",
              answer, static_cast<unsigned long long>(at), whole_wall);

  ASSERT_EQ(run_binary({"resume", (dir / "B").string(), "--threads", "1", "--no-progress"}, dir / "R.log"), 0)
      << read_text(dir / "R.log");
  const nlohmann::json sr = summary(dir / "B");
  EXPECT_EQ(sr["status"], "completed");
  EXPECT_EQ(sr["interrupted"], false);
  EXPECT_EQ(sr["parts"], 2);
  // Both parts' summaries record the --set overrides that made the scenario.
  std::vector<std::string> sets;
  for (std::size_t k = 0; k + 1 < args.size(); ++k)
    if (args[k] == "--set") sets.push_back(args[k + 1]);
  EXPECT_EQ(sb["overrides"].get<std::vector<std::string>>(), sets);
  EXPECT_EQ(sr["overrides"].get<std::vector<std::string>>(), sets);
  EXPECT_EQ(sr["resumed_from"]["step"], at);
  EXPECT_EQ(sr["steps"], summary(dir / "A")["steps"]);
  EXPECT_FALSE(fs::exists(dir / "B" / kCheckpointFile));  // a completed run has nothing to resume
  const std::string dump_a = read_text(dir / "A" / "dump.lammpstrj");
  EXPECT_GT(dump_a.size(), 100000u);
  EXPECT_TRUE(dump_a == read_text(dir / "B" / "dump.lammpstrj")) << "dump.lammpstrj differs";
  EXPECT_TRUE(read_text(dir / "A" / "series.csv") == read_text(dir / "B" / "series.csv")) << "series.csv differs";
  // The two parts are joined into one playable video.mp4 with the
  // uninterrupted run's frames; video_part2.mp4 is gone.
  const long joined = video_frames(dir / "B" / "video.mp4");
  const long whole = video_frames(dir / "A" / "video.mp4");
  EXPECT_GT(joined, part1);
  EXPECT_EQ(joined, whole);
  EXPECT_FALSE(fs::exists(dir / "B" / "video_part2.mp4"));
  EXPECT_EQ(sr["video"]["file"], "video.mp4");
  EXPECT_EQ(sr["video"]["frames"], whole);
  std::printf("measured: dump %zu bytes and series.csv equal byte for byte; video frames %ld + %ld joined = %ld\n",
              dump_a.size(), part1, joined - part1, whole);
  fs::remove_all(dir);
}

// A run killed (SIGKILL) after a periodic checkpoint, with output written
// after it: resume refuses an edited scenario.toml and a corrupt
// checkpoint.bin (offering checkpoint.prev.bin, touching nothing), then
// continues from checkpoint.prev.bin; the outputs, cut back to the
// checkpoint's lengths, equal the uninterrupted run's.
TEST(ReliabilityCli, KilledRunResumesFromThePreviousCheckpoint) {
  const fs::path dir = empty_dir("kill");
  // Several 0.5 s checkpoints before it ends, also on an idle machine:
  // 3e6 steps of 130 discs, about 4 s of wall time at 1e8 particle-steps/s.
  const auto args = small_run(60.0);
  ASSERT_EQ(run_binary(with({"run", kStripes, "--no-video", "--out", (dir / "A").string()}, args), dir / "A.log"), 0)
      << read_text(dir / "A.log");

  const fs::path B = dir / "B";
  Child b(with({"run", kStripes, "--out", B.string(), "--set", "checkpoint.interval=0.5"}, args), dir / "B.log");
  // Two checkpoints, then dump output beyond the second one (the next
  // checkpoint is 0.5 s of wall time away).
  std::uint64_t first = 0;
  ASSERT_TRUE(wait_for(b, [&] { return (first = checkpoint_step(B)) > 0; })) << read_text(dir / "B.log");
  Checkpoint last;
  ASSERT_TRUE(wait_for(b, [&] {
    try {
      last = read_checkpoint(B / kCheckpointFile);
    } catch (const std::exception&) {
      return false;
    }
    return last.step > first && size_of(B / "dump.lammpstrj") > last.dump.bytes;
  })) << "the run ended before two checkpoints; make it longer";
  b.signal(SIGKILL);
  ASSERT_EQ(b.wait(), -SIGKILL);
  EXPECT_EQ(summary(B)["status"], "incomplete");  // the marker written at the start
  const Checkpoint prev = read_checkpoint(B / kCheckpointPrevFile);
  const Checkpoint cur = read_checkpoint(B / kCheckpointFile);
  // Equal only if the kill fell between the two renames of a checkpoint
  // write (both names then hold the same, intact checkpoint).
  EXPECT_LE(prev.step, cur.step);
  const std::uintmax_t dump_len = size_of(B / "dump.lammpstrj"), series_len = size_of(B / "series.csv");
  EXPECT_GT(dump_len, prev.dump.bytes);  // there is output to cut back
  std::printf("measured: killed with checkpoints at steps %llu and %llu; dump %ju bytes (%llu at the previous "
              "checkpoint), series %ju bytes (%llu)\n",
              static_cast<unsigned long long>(prev.step), static_cast<unsigned long long>(cur.step), dump_len,
              static_cast<unsigned long long>(prev.dump.bytes), series_len,
              static_cast<unsigned long long>(prev.series.bytes));

  // An edited scenario.toml is refused.
  const std::string toml = read_text(B / "scenario.toml");
  std::ofstream(B / "scenario.toml", std::ios::app) << "# edited\n";
  EXPECT_EQ(run_binary({"resume", B.string(), "--threads", "1", "--no-progress"}, dir / "R1.log"), 2);
  EXPECT_NE(read_text(dir / "R1.log").find("differs from the scenario the checkpoint"), std::string::npos)
      << read_text(dir / "R1.log");
  std::ofstream(B / "scenario.toml", std::ios::binary | std::ios::trunc) << toml;

  // A corrupt checkpoint.bin is refused, the previous one offered.
  {
    // A new file renamed over it: checkpoint.prev.bin may be a hard link to the same inode.
    std::string bytes = read_text(B / kCheckpointFile);
    bytes[bytes.size() / 2] ^= 0x40;
    std::ofstream(B / "damaged.bin", std::ios::binary | std::ios::trunc) << bytes;
    fs::rename(B / "damaged.bin", B / kCheckpointFile);
  }
  EXPECT_EQ(run_binary({"resume", B.string(), "--threads", "1", "--no-progress"}, dir / "R2.log"), 2);
  const std::string r2 = read_text(dir / "R2.log");
  std::printf("measured: refusal: %s", r2.c_str());
  for (const char* w : {"checkpoint.bin: corrupt: the payload checksum does not match", "checkpoint.prev.bin is intact",
                        "--checkpoint"})
    EXPECT_NE(r2.find(w), std::string::npos) << r2;
  EXPECT_EQ(size_of(B / "dump.lammpstrj"), dump_len);  // a refused resume touches nothing
  EXPECT_EQ(size_of(B / "series.csv"), series_len);

  ASSERT_EQ(run_binary({"resume", B.string(), "--checkpoint", (B / kCheckpointPrevFile).string(), "--threads", "1",
                        "--no-progress"},
                       dir / "R3.log"),
            0)
      << read_text(dir / "R3.log");
  EXPECT_TRUE(fs::exists(B / "checkpoint.refused.bin"));
  EXPECT_EQ(summary(B)["status"], "completed");
  EXPECT_TRUE(read_text(dir / "A" / "dump.lammpstrj") == read_text(B / "dump.lammpstrj")) << "dump differs";
  EXPECT_TRUE(read_text(dir / "A" / "series.csv") == read_text(B / "series.csv")) << "series.csv differs";
  // The killed part's video.mp4 was never closed (no index): the parts are
  // kept, not joined, and the summary lists both (a join leaves one, video.mp4).
  EXPECT_GE(video_frames(B / "video_part2.mp4"), 1);
  const nlohmann::json parts = summary(B)["video_parts"];
  ASSERT_EQ(parts.size(), 2u) << summary(B).dump();
  EXPECT_EQ(parts[0]["file"], "video.mp4");
  EXPECT_EQ(parts[1]["file"], "video_part2.mp4");
  EXPECT_EQ(summary(B)["video"]["file"], "video_part2.mp4");
  EXPECT_TRUE(fs::exists(B / "video.mp4"));
  fs::remove_all(dir);
}

// SIGTERM exits 143 with a checkpoint; a second signal exits at once,
// without the final summary (it stays "incomplete").
TEST(ReliabilityCli, SigtermAndASecondSignal) {
  const fs::path dir = empty_dir("sigterm");
  const auto args = small_run(3.0);
  {
    Child c(with({"run", kStripes, "--out", (dir / "T").string()}, args), dir / "T.log");
    ASSERT_TRUE(wait_for(c, [&] { return size_of(dir / "T" / "series.csv") > 2000; }));
    c.signal(SIGTERM);
    EXPECT_EQ(c.wait(), 143) << read_text(dir / "T.log");
    const nlohmann::json s = summary(dir / "T");
    EXPECT_EQ(s["interrupted"], true);
    EXPECT_EQ(s["signal"], "SIGTERM");
    EXPECT_TRUE(fs::exists(dir / "T" / kCheckpointFile));
    EXPECT_GE(video_frames(dir / "T" / "video.mp4"), 1);
  }
  {
    Child c(with({"run", kStripes, "--out", (dir / "U").string()}, args), dir / "U.log");
    ASSERT_TRUE(wait_for(c, [&] { return size_of(dir / "U" / "series.csv") > 2000; }));
    c.signal(SIGINT);
    c.signal(SIGTERM);  // another signal, so that the two cannot merge
    // 128 + whichever of the two the kernel delivered second.
    const int rc = c.wait();
    EXPECT_TRUE(rc == 130 || rc == 143) << rc << "\n" << read_text(dir / "U.log");
    EXPECT_EQ(summary(dir / "U")["status"], "incomplete");
    EXPECT_NE(read_text(dir / "U.log").find("second signal: exiting at once"), std::string::npos);
  }
  fs::remove_all(dir);
}

// Soft contacts (contact.kn = 10 g/s^2) let discs overlap deeply: the guard
// stops the run (exit 1) naming the disc, step, backend and cause, leaves
// failure_state.lammpstrj and a checkpoint from which resume meets the same
// failure.
TEST(ReliabilityCli, GuardStopsABlownUpRunReproducibly) {
  const fs::path dir = empty_dir("guard");
  const std::vector<std::string> args = {"--set", "contact.kn=10", "--set", "run.dt=1e-4", "--set",
                                         "run.duration=5", "--threads", "1", "--no-progress", "--no-video"};
  const fs::path F = dir / "F";
  ASSERT_EQ(run_binary(with({"run", kStripes, "--out", F.string()}, args), dir / "F.log"), 1)
      << read_text(dir / "F.log");
  const std::string log = read_text(dir / "F.log");
  for (const char* w : {"error: disc ", "at step ", "backend reference", "overlaps disc", "likely cause: contacts too soft",
                        "contact.kn = 10", "to reproduce: trayseg resume"})
    EXPECT_NE(log.find(w), std::string::npos) << log;
  std::printf("measured: %s", log.c_str());
  const nlohmann::json s = summary(F);
  EXPECT_EQ(s["status"], "failed");
  EXPECT_EQ(s["failure_details"]["backend"], "reference");
  EXPECT_TRUE(s.contains("outputs"));  // marked partial
  EXPECT_TRUE(fs::exists(F / "failure_state.lammpstrj"));
  const std::uint64_t step = s["failure_details"]["step"], disc = s["failure_details"]["disc"];
  ASSERT_TRUE(fs::exists(F / kCheckpointFile));
  EXPECT_LT(read_checkpoint(F / kCheckpointFile).step, step);
  ASSERT_EQ(run_binary({"resume", F.string(), "--threads", "1", "--no-progress"}, dir / "R.log"), 1)
      << read_text(dir / "R.log");
  const nlohmann::json r = summary(F);
  EXPECT_EQ(r["failure_details"]["step"], step);
  EXPECT_EQ(r["failure_details"]["disc"], disc);
  fs::remove_all(dir);
}

// Box2D: resume restores positions, velocities, step, fixed flags and
// accumulators, not the contact cache (physics/box2d/box2d_checkpoint.cpp, save()). The
// outputs up to the checkpoint are those of the uninterrupted run, the
// resumed run has the same frames and rows; what follows departs from it.
TEST(ReliabilityCli, Box2DResumeContinuesTheRun) {
  const fs::path dir = empty_dir("box2d");
  const auto args = with(small_run(12.0, "box2d"), {"--no-video"});
  ASSERT_EQ(run_binary(with({"run", kStripes, "--out", (dir / "A").string()}, args), dir / "A.log"), 0)
      << read_text(dir / "A.log");
  Child b(with({"run", kStripes, "--out", (dir / "B").string()}, args), dir / "B.log");
  ASSERT_TRUE(wait_for(b, [&] { return size_of(dir / "B" / "dump.lammpstrj") > 100000; }))
      << "the run ended before the signal; make it longer";
  b.signal(SIGINT);
  ASSERT_EQ(b.wait(), 130) << read_text(dir / "B.log");
  const Checkpoint c = read_checkpoint(dir / "B" / kCheckpointFile);
  ASSERT_EQ(run_binary({"resume", (dir / "B").string(), "--threads", "1", "--no-progress"}, dir / "R.log"), 0)
      << read_text(dir / "R.log");
  const std::string da = read_text(dir / "A" / "dump.lammpstrj"), db = read_text(dir / "B" / "dump.lammpstrj");
  const std::string sa = read_text(dir / "A" / "series.csv"), sb = read_text(dir / "B" / "series.csv");
  EXPECT_EQ(da.substr(0, c.dump.bytes), db.substr(0, c.dump.bytes));
  EXPECT_EQ(sa.substr(0, c.series.bytes), sb.substr(0, c.series.bytes));
  auto count = [](const std::string& s, const std::string& w) {
    std::size_t k = 0;
    for (auto p = s.find(w); p != std::string::npos; p = s.find(w, p + 1)) ++k;
    return k;
  };
  EXPECT_EQ(count(da, "ITEM: TIMESTEP"), count(db, "ITEM: TIMESTEP"));
  EXPECT_EQ(count(sa, "\n"), count(sb, "\n"));
  // How far the continuation departs: the last line of each file.
  const auto last_row = [](const std::string& s) {
    const auto e = s.find_last_of('\n', s.size() - 2);
    return s.substr(e + 1);
  };
  std::printf("measured: box2d resumed at step %llu; dump %s after it; last series row uninterrupted %s"
              "                                resumed       %s",
              static_cast<unsigned long long>(c.step), da == db ? "equal" : "differs", last_row(sa).c_str(),
              last_row(sb).c_str());
  EXPECT_EQ(summary(dir / "B")["status"], "completed");
  fs::remove_all(dir);
}

// SIGINT while the initial state is packed (the glass point at total 0.88
// takes seconds to pack): the command ends at once with exit 130 and says
// so on stderr; the output folder was never made. Before, it exited 130 in
// silence.
TEST(ReliabilityCli, SignalWhilePackingSaysSoAndWritesNothing) {
  const fs::path dir = empty_dir("packing_signal");
  Child c({"run", std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/glass.toml", "--out", (dir / "out").string(),
           "--no-video"},
          dir / "log");
  ASSERT_TRUE(wait_for(c, [&] { return read_text(dir / "log").find("packing") != std::string::npos; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_TRUE(c.running()) << "packing ended before the signal: " << read_text(dir / "log");
  c.signal(SIGINT);
  EXPECT_EQ(c.wait(30), 130);
  const std::string log = read_text(dir / "log");
  EXPECT_NE(log.find("trayseg: interrupted while preparing the run"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

// The pid of the process whose command line holds `arg` (and is not this
// one), or -1: the `trayseg run` a sweep started for a point.
pid_t process_with_argument(const std::string& arg) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string cmd = read_text(e.path() / "cmdline");  // NUL-separated
    if (pid_t(std::stol(name)) != ::getpid() && cmd.find(std::string("run") + '\0') != std::string::npos &&
        cmd.find(arg + '\0') != std::string::npos)
      return pid_t(std::stol(name));
  }
  return -1;
}

// A sweep point interrupted part-way continues from its checkpoint when the
// sweep is run again, and ends with the bits of a sweep never interrupted.
TEST(ReliabilityCli, SweepResumesAnInterruptedPointFromItsCheckpoint) {
  const fs::path dir = empty_dir("sweep_resume");
  auto sweep = [&](const fs::path& out) {
    return with({"sweep", kStripes, "--grid", "run.seed=1", "--jobs", "1", "--no-progress", "--out", out.string()},
                {"--set", "species.big.count=40", "--set", "species.small.count=90", "--set", "run.duration=10",
                 "--set", "run.dump_interval=0.05", "--set", "run.dt=2e-5", "--window", "1"});
  };
  ASSERT_EQ(run_binary(sweep(dir / "A"), dir / "A.log"), 0) << read_text(dir / "A.log");
  const fs::path point = dir / "B" / "p000";
  {
    Child b(sweep(dir / "B"), dir / "B.log");
    auto frames_written = [&] {
      const std::string d = read_text(point / "dump.lammpstrj");
      std::size_t count = 0;
      for (std::size_t p = d.find("ITEM: TIMESTEP"); p != std::string::npos; p = d.find("ITEM: TIMESTEP", p + 1)) ++count;
      return count;
    };
    pid_t run = -1;
    ASSERT_TRUE(wait_for(b, [&] { return frames_written() >= 3 && (run = process_with_argument(point.string())) > 0; }))
        << "the point ended before the signal; make it longer";
    ::kill(run, SIGINT);  // as a Ctrl-C would reach the sweep's runs
    EXPECT_EQ(b.wait(), 1) << read_text(dir / "B.log");  // the sweep ends, a point not completed
  }
  ASSERT_EQ(summary(point)["status"], "interrupted") << read_text(dir / "B" / "logs" / "p000.log");
  ASSERT_TRUE(fs::exists(point / kCheckpointFile));
  ASSERT_EQ(run_binary(sweep(dir / "B"), dir / "B2.log"), 0) << read_text(dir / "B2.log");
  EXPECT_NE(read_text(dir / "B" / "logs" / "p000.log").find("resuming"), std::string::npos)
      << read_text(dir / "B" / "logs" / "p000.log");
  EXPECT_EQ(summary(point)["status"], "completed");
  EXPECT_EQ(read_text(point / "dump.lammpstrj"), read_text(dir / "A" / "p000" / "dump.lammpstrj"));
  EXPECT_EQ(read_text(point / "series.csv"), read_text(dir / "A" / "p000" / "series.csv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace trayseg::test
