#include "app/setup/resources.hpp"

#include "physics/model/constants.hpp"
#include "physics/reference/reference_backend.hpp"
#include "physics/setup/packing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace trayseg {
namespace {

// Memory. Peak resident memory (VmHWM, as /usr/bin/time -f %M prints it) of
// whole commands on this machine (Release build), and of their parts with a
// probe that resets VmHWM (writing 5 to /proc/self/clear_refs) around
// build_initial_state and around make_backend plus Simulation::run_until.
//
// What every command has whatever its size (bytes): 72924 kB for
//   trayseg run scenarios/stripes.toml --set run.duration=0.003 --no-video --threads 1
// (993 discs), 91864 kB with its video (--set run.duration=0.5); a video
// of 254081 discs added 45 MB (266096 against 221072 kB; its frame is
// capped at 1920 px), so 75 MB + 45 MB, rounded up.
constexpr double kBaseBytes = 130e6;
// A run per disc without its backend (bytes): the initial state, the
// driver's copy, a dump frame's text (132 B per disc, heaptrack), the
// analyses of a series row. The run above with --set tray.Lx=320 --set
// tray.Ly=160 (63520 discs) peaked at 104532 kB, with 640 x 320 (254081
// discs) at 219768 kB: 619 B per disc, less the reference backend's 89.
constexpr double kRunBytesPerDisc = 530;
// The backends per disc (bytes), from the probe: the reference 89 B at
// 254081 discs, 122 at 63520 (its neighbour lists); Box2D 1003 at 254081,
// 1033 at 63520 (bodies, fixtures, contacts). The same two commands from a
// dump of 63520 discs (init.kind = "file") peaked at 110676 kB
// (reference) and 158428 kB (--set run.backend=box2d): 770 B per disc more.
constexpr double kReferenceBytesPerDisc = 125;
// From ReferenceOptions::one_loop_from discs per thread the reference also
// holds each list entry's owner (4 B per entry): +22 B per disc at 15880
// discs, +47 at 99251 (bench --scale, peak per disc 277 -> 299 and 324).
constexpr double kOneLoopBytesPerDisc = 50;
// From ReferenceOptions::sweep_from discs per thread it steps in sweeps,
// which hold a third buffer of positions and velocities and a copy of the
// forces: 48 B per disc (bench --scale, peak per disc 293 -> 341 B at
// 999451 discs).
constexpr double kSweepBytesPerDisc = 48;
constexpr double kBox2DBytesPerDisc = 1040;
// The packing per disc, the initial state included (bytes), from the
// probe: 215-222 B for the soft stage (stripes, 15880 to 254081 discs);
// 342 B at 0.82 (5024 discs) and 484 B at 0.88 (glass, 4307 discs) for
// the event-driven stage, whose tables shrink per disc as N grows. The
// soft stage renumbered by tiles (PackingRequest::renumber_from) holds a
// renumbered copy: 35 B per disc more (maximum resident set of the
// packing alone, 297,751 discs: 63,968 kB against 53,688 kB).
constexpr double kPackBytesPerDisc = 220, kTiledPackBytesPerDisc = 255, kDensePackBytesPerDisc = 500;
// Reading a dump (init.kind = "file") holds every frame: per byte of the
// file (bytes / byte). A 20-frame dump of 63520 discs (105.6 MB) peaked at
// 130260 kB, 57 MB above the base: 0.56.
constexpr double kDumpBytesPerFileByte = 0.6;
// The initial state it leaves, per disc (bytes): the probe's resident
// memory after build_initial_state, 64-67 B per disc from 63520 discs on.
constexpr double kStateBytesPerDisc = 64;
// Refuse what needs more than this share of MemAvailable (1): the rest is
// the margin for other processes and for the estimate's error.
constexpr double kMemoryShare = 0.8;

// Time. The soft packing stage (up to a total area fraction of 0.80):
// seconds = kPackSeconds * (N / 1000)^kPackExponent, fitted to the
// summary.json init_wall_time of the runs above (tray 40 f x 20 f cm, f =
// 1, 4, 8, 16): 0.117 s for 993 discs, 3.18 s for 15880, 15.2 s for 63520,
// 83.9 s for 254081. The time grows faster than N not by FIRE's
// iterations (3514 for 993 discs, 4018 for 99,251, 3910 for 999,451) but
// by cache misses: the discs are numbered at random. From
// PackingRequest::renumber_from discs on, the packer renumbers them by
// tiles: seconds = kTiledPackSeconds * (N / 1e6)^kTiledPackExponent, from
// the CPU time of one thread on the bench scene: 30.5 s for 297,751
// discs, 135 s for 999,451 (2026-12-22, docs/speed.md).
constexpr double kPackSeconds = 0.12, kPackExponent = 1.19;
constexpr double kTiledPackSeconds = 135, kTiledPackExponent = 1.23;
// The event-driven stage above 0.80, per disc (s), timed around
// build_initial_state: 0.82 (big 0.40, small 0.42): 4.5 s for 1256 discs,
// 18.1 s for 5024; 0.85 (with init.max_overlap = 0.02): 5.6 s for 1216;
// glass (0.88, scenarios/glass.toml): 19.0 s for 1077, 50.9 s for 4307.
constexpr double kDensePackSecondsPerDisc = 4e-3, kGlassPackSecondsPerDisc = 1.8e-2;
// The reference backend per thread (particle-steps/s), with the SIMD first
// half and the one-loop forces (docs/speed.md, `trayseg bench --scale
// 1,16,100,1007`, 2026-12-22): 9.8e7-1.05e8 at 993 discs, 8.3-9.2e7 at
// 15880, 8.1-8.8e7 at 99251, 4.6e7 at 999451, i.e. below each of them
// kReferenceRate * (N / 1000)^kReferenceExponent (1e8, 7.3e7, 5.9e7,
// 4.5e7); a second thread adds 0.3-0.8 of one (bench), counted as half.
constexpr double kReferenceRate = 1e8, kReferenceExponent = -0.115, kExtraThreadShare = 0.5;
// Box2D (one thread), particle-steps/s: its cost per disc grows with N:
// 1.9e6 at 993 discs, 5.2e5 at 15880, 3.2e5 at 63520 (box2d.dt = 1e-3,
// probe), and 1.8e4 at 254081 when the machine ran the others 3.9x slower
// (so about 7e4): kBox2DRate * (N / 1000)^-0.6, below each measurement.
constexpr double kBox2DRate = 1.9e6, kBox2DExponent = -0.6;

constexpr double kMinute = 60, kDay = 86400;

// Discs a species of a packed start has, as a real number (no overflow).
double species_discs(const SpeciesSpec& sp, double Lx, double Ly) {
  if (sp.count) return double(*sp.count);
  return sp.area_fraction.value_or(0) * 4 * Lx * Ly / (kPi * sp.mean_square_diameter());
}

// The dump an init.file stands for, its size and the discs of its first
// frame (at most one per 16 bytes: an atom line is longer, so that a
// header announcing more than the file holds is not believed).
struct DumpSize {
  double bytes = 0, discs = 0;
};
DumpSize dump_size(const std::string& init_file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p = init_file;
  if (fs::is_directory(p, ec)) p /= "dump.lammpstrj";
  DumpSize d;
  const auto size = fs::file_size(p, ec);
  if (ec) return d;  // the reader reports it
  d.bytes = double(size);
  std::ifstream in(p);
  std::string line;
  for (int i = 0; i < 40 && std::getline(in, line); ++i)
    if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0 && std::getline(in, line)) {
      const double n = std::strtod(line.c_str(), nullptr);
      d.discs = std::isfinite(n) && n > 0 ? std::min(n, d.bytes / 16) : 0;
      break;
    }
  return d;
}

// MemAvailable of /proc/meminfo (bytes); 0 if unknown.
double mem_available() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024;
  return 0;
}

// "400000", "4e7": six significant digits, for a tray size.
std::string size_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

std::string duration_text(double s) {
  char buf[48];
  if (s < 100) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 6000) std::snprintf(buf, sizeof buf, "%.0f min", s / kMinute);
  else if (s < 2 * kDay) std::snprintf(buf, sizeof buf, "%.2g h", s / 3600);
  else if (s < 730 * kDay) std::snprintf(buf, sizeof buf, "%.3g days", s / kDay);
  else std::snprintf(buf, sizeof buf, "%.3g years", s / (365.25 * kDay));
  return buf;
}

std::string bytes_text(double b) {
  char buf[48];
  if (b < 1e9) std::snprintf(buf, sizeof buf, "%.0f MB", b / 1e6);
  else if (b < 1e12) std::snprintf(buf, sizeof buf, "%.3g GB", b / 1e9);
  else std::snprintf(buf, sizeof buf, "%.3g TB", b / 1e12);
  return buf;
}

ResourceEstimate estimate_resources(const Scenario& s, const ResourceOptions& o) {
  ResourceEstimate e;
  double read_bytes = 0, pack_bytes = 0;
  if (s.init_kind == "file") {
    const DumpSize d = dump_size(s.init_file);
    e.discs = d.discs;
    read_bytes = kDumpBytesPerFileByte * d.bytes;
  } else {
    const double fb = s.big.nominal_area_fraction(s.Lx, s.Ly), fs = s.small.nominal_area_fraction(s.Lx, s.Ly);
    e.discs = species_discs(s.big, s.Lx, s.Ly) + species_discs(s.small, s.Lx, s.Ly);
    const double phi = s.init_kind == "layers" ? 2 * std::max(fb, fs) : fb + fs;  // of the densest band
    const double n = e.discs;
    if (phi <= 0.80) {
      const bool tiled = n >= double(PackingRequest{}.renumber_from);  // the packer renumbers by tiles
      pack_bytes = (tiled ? kTiledPackBytesPerDisc : kPackBytesPerDisc) * n;
      e.pack_seconds = tiled ? kTiledPackSeconds * std::pow(n / 1e6, kTiledPackExponent)
                             : kPackSeconds * std::pow(std::max(n, 1.0) / 1000, kPackExponent);
    } else {
      pack_bytes = kDensePackBytesPerDisc * n;
      e.pack_seconds = (phi <= 0.85 ? kDensePackSecondsPerDisc : kGlassPackSecondsPerDisc) * n;
    }
  }
  double per_disc = kRunBytesPerDisc;
  const std::vector<std::string> backends = o.backends.empty() ? std::vector<std::string>{s.backend} : o.backends;
  const double per_thread = e.discs / std::max(o.threads, 1);
  const bool one_loop = per_thread >= double(ReferenceOptions{}.one_loop_from);
  const bool sweeps = per_thread >= double(ReferenceOptions{}.sweep_from);
  for (const std::string& b : backends)
    per_disc += b == "box2d" ? kBox2DBytesPerDisc
                             : kReferenceBytesPerDisc + (one_loop ? kOneLoopBytesPerDisc : 0) +
                                   (sweeps ? kSweepBytesPerDisc : 0);
  e.bytes = kBaseBytes + std::max({pack_bytes, read_bytes + kStateBytesPerDisc * e.discs, per_disc * e.discs});
  e.steps = s.duration / s.backend_dt();
  if (o.runs) {
    for (const std::string& b : backends) {
      const double rate = b == "box2d" ? kBox2DRate * std::min(1.0, std::pow(std::max(e.discs, 1.0) / 1000, kBox2DExponent))
                                       : kReferenceRate * std::min(1.0, std::pow(std::max(e.discs, 1.0) / 1000, kReferenceExponent)) *
                                             (1 + kExtraThreadShare * (std::max(o.threads, 1) - 1));
      e.run_seconds += e.discs * e.steps / rate;
    }
  }
  e.available = o.mem_available > 0 ? o.mem_available : mem_available();
  return e;
}

ResourceEstimate check_resources(const Scenario& s, const ResourceOptions& o, std::vector<std::string>* notes,
                                 std::vector<std::string>* warnings) {
  const ResourceEstimate e = estimate_resources(s, o);
  const std::string discs = short_number(std::round(e.discs)) + " discs";  // the expected count, a whole number
  if (e.available > 0 && !(e.bytes <= kMemoryShare * e.available))
    throw ScenarioCombinationError(
        s.where() + ": " + (s.init_kind == "file" ? "the dump's " + discs + " (init.file)" : discs + " on the " +
                            size_text(s.Lx) + " x " + size_text(s.Ly) + " cm tray") +
        " need about " + short_number(e.bytes) + " bytes (" + bytes_text(e.bytes) + ") of memory; this machine has " +
        bytes_text(e.available) + " available (MemAvailable of /proc/meminfo), of which a command may use " +
        short_number(100 * kMemoryShare) + "%: use a smaller tray, lower area fractions or fewer discs");
  if (notes && e.pack_seconds > kMinute)
    notes->push_back("packing the initial state of " + discs + " is expected to take about " +
                     duration_text(e.pack_seconds));
  const bool reference = o.backends.empty() ? s.backend != "box2d"
                                            : std::count(o.backends.begin(), o.backends.end(), "reference") > 0;
  const int threads = std::max(o.threads, 1);
  if (notes && e.run_seconds > kMinute)
    notes->push_back("the run (" + discs + ", " + short_number(e.steps) + " steps) is expected to take about " +
                     duration_text(e.run_seconds) +
                     (reference ? " (the reference on " + std::to_string(threads) + (threads > 1 ? " threads)" : " thread)")
                                : std::string(" (Box2D, one thread)")));
  const double total = e.pack_seconds + e.run_seconds;
  if (warnings && total > kDay)
    warnings->push_back("the expected wall time, about " + duration_text(total) +
                        ", is above a day: a smaller tray, a shorter run.duration or more threads shorten it");
  return e;
}

}  // namespace trayseg
