// The C++ side of the Python module (no Python in here): a Simulation made
// the way `trayseg run` and `trayseg resume` make theirs, with what those
// commands keep beside it (the scenario, the initial state, the last state
// that passed the guard), checkpoints written to a file of the caller's
// choosing, and a dump recorder. Thin layers over app/driver, app/io and
// app/setup; nothing here steps a backend except through the Simulation.
#pragma once

#include "app/driver/simulation.hpp"
#include "app/io/checkpoint.hpp"
#include "app/io/scenario.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace trayseg::python {

struct Session {
  Scenario scenario;
  std::string scenario_toml;  // the resolved scenario (Scenario::to_toml(), or the checkpoint's copy)
  DiscState init;             // the state the backend was created from
  std::unique_ptr<Simulation> sim;
  double wall_before = 0;     // wall time of the run loop in the parts before a resume (s)
  double init_wall = 0;       // building the initial state (s)
  std::uint32_t parts = 1;    // 1 + the number of resumes
  // The last state that passed the guard, as Backend::save() bytes.
  std::vector<std::uint8_t> good;
  std::uint64_t good_step = 0;
};

// The options of a run's Simulation (guard limits of the scenario), without
// progress line or signals: the Python layer does both between chunks.
SimulationOptions simulation_options(const Scenario& s);

// A fresh run as `trayseg run` prepares it (app/driver/run.cpp, prepare()),
// without the output folder: load and check FILE with the overrides (its
// warnings to *warnings), the initial state (built from the scenario, or
// `custom` when given: discs as they are, the scenario's species counts and
// [init] ignored, as for init.kind = "file"), the initial-state guard,
// the backend with `threads` worker threads (0 = all cores) and its
// overlap check. Throws ScenarioError for a refused scenario and
// std::invalid_argument for a refused custom state.
Session open_scenario(const std::string& file, const std::vector<std::string>& overrides, int threads,
                      const DiscState* custom, std::vector<std::string>* warnings);

// A run continued from a checkpoint file, as `trayseg resume` reads one
// (app/driver/run.cpp, resume_command()), without the run folder's output
// checks: any checkpoint of this format version (a run folder's
// checkpoint.bin or a file written by write_checkpoint_file). Throws
// CheckpointError with the resume command's messages.
Session open_checkpoint(const std::filesystem::path& file, int threads);

// Checks `custom` before a backend is made from it: the same number of
// entries in every array, finite values, x in [0, Lx) and y in [0, Ly]
// (cm), diameters > 0 (cm), species 0 or 1, fixed 0 or 1. Throws
// std::invalid_argument naming the array, the entry and the value.
void check_custom_state(const DiscState& custom, const Model& m);

// The last good state is the state now (it passed the guard).
void keep_good(Session& s);
// Back to the last good state (after a guard stop).
void restore_good(Session& s);

// The checkpoint of the state now (dump and series marks empty, no video).
Checkpoint checkpoint_of(const Session& s);
// Atomic write to FILE (FILE.tmp, fsync, rename); throws std::runtime_error.
void write_checkpoint_file(const std::filesystem::path& file, const Checkpoint& c);

// A dump file written as the Simulation advances: a frame (app/io/dump.hpp,
// the format of dump.lammpstrj) at every step of its Cadence, the grid
// k * interval from t = 0 that `trayseg run` samples.
class DumpRecorder final : public Observer {
 public:
  // Creates (append: continues) the file; throws std::runtime_error. Each
  // frame is flushed, so that the file can be read while the run goes on.
  DumpRecorder(const std::filesystem::path& file, const Model& m, Cadence c, bool append);
  std::uint64_t next_sample(std::uint64_t step) const override { return cadence_.next_after(step); }
  void sample(const Frame& f) override { write(f.time, f.step, *f.state); }
  void write(double time, std::uint64_t step, const DiscState& s);
  void close() { out_.close(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::ofstream out_;
  Model m_;
  Cadence cadence_;
};

}  // namespace trayseg::python
