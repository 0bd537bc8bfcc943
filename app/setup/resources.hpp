// What a scenario will cost before any work starts: memory (against what
// this machine has free) and the wall time of the packing and of the run,
// from costs per disc measured on this project's 2-core machine (the
// constants and the commands that measured them are in resources.cpp).
// load_for_output (app/io/output_folder.cpp) calls check_resources, so
// every command that loads a scenario refuses one that cannot fit.
#pragma once

#include "app/io/scenario.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace trayseg {

struct ResourceOptions {
  int threads = 1;                    // worker threads of the reference backend (threads)
  std::vector<std::string> backends;  // backends the command holds at once (names); empty: run.backend
  bool runs = true;                   // the command runs the scenario for run.duration (false: builds the state only)
  double mem_available = 0;           // memory the command may use (bytes); 0: MemAvailable of /proc/meminfo
};

struct ResourceEstimate {
  double discs = 0;          // discs of the initial state (discs; a double: it may be beyond any integer type)
  double steps = 0;          // steps of the run (steps)
  double bytes = 0;          // peak memory of the command (bytes)
  double pack_seconds = 0;   // wall time of the packing (s); 0 for init.kind = "file"
  double run_seconds = 0;    // wall time of the run (s); 0 when !runs
  double available = 0;      // memory this machine has free (bytes); 0 if unknown
};

// The estimate alone (reads the dump's header for init.kind = "file").
ResourceEstimate estimate_resources(const Scenario& s, const ResourceOptions& o = {});

// Refuses (ScenarioCombinationError naming the scenario, the disc count and
// the bytes needed) a scenario that needs more than 80% of the memory
// available. Notes (packing or run above a minute) and warnings (above a
// day of wall time) are appended to *notes / *warnings.
ResourceEstimate check_resources(const Scenario& s, const ResourceOptions& o = {},
                                 std::vector<std::string>* notes = nullptr,
                                 std::vector<std::string>* warnings = nullptr);

// "45 s", "12 min", "3.4 h", "5.2 days", "3.1 years".
std::string duration_text(double seconds);
// "850 MB", "6.2 GB", "1.9e4 TB".
std::string bytes_text(double bytes);

}  // namespace trayseg
