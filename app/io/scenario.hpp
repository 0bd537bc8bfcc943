// Scenario files: TOML, cgs units. Every key, its type, default, bounds and
// unit is listed once, in the schema of scenario.cpp; parsing, validation,
// --set overrides and the resolved scenario.toml all come from that list.
#pragma once

#include "physics/backend.hpp"
#include "physics/box2d/box2d_backend.hpp"

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace trayseg {

// Bad input: the message names the file, the key, the value and what is allowed.
struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Every key and value is valid on its own, but together they are not (an
// area fraction that cannot be packed on this tray, a dt above the limit of
// this stiffness, a tray narrower than two discs): a point of a sweep grid
// may be such a scenario and is then left out, where a value that is wrong
// on its own (a typo) stops the sweep.
struct ScenarioCombinationError : ScenarioError {
  using ScenarioError::ScenarioError;
};

struct SpeciesSpec {
  double mass = 1;         // M (g)
  double drag = 0.28;      // mu (g/s)
  double diameter = 1;     // mean D (cm)
  double diameter_sd = 0;  // standard deviation of D (cm); Gaussian cut at +-3 sd
  // One of the two is set after parsing (neither for init.kind = "file"): a
  // scenario that gives neither takes the stripes point, 0.30 big, 0.34 small.
  std::optional<double> area_fraction;  // Phi of eq. (6) (1)
  std::optional<std::int64_t> count;    // number of discs (discs)

  // <D^2> of the distribution, D^2 + sd^2 (cm^2), as eq. (6) uses it.
  double mean_square_diameter() const { return diameter * diameter + diameter_sd * diameter_sd; }
  // Phi from area_fraction, or from count by eq. (6) (1); 0 if neither is set.
  double nominal_area_fraction(double Lx, double Ly) const {
    if (area_fraction) return *area_fraction;
    if (count) return double(*count) * kPi * mean_square_diameter() / (4 * Lx * Ly);
    return 0;
  }
};

struct Scenario {
  std::string source;  // the file it was read from
  std::vector<std::string> overrides;  // the --set items applied, in order ("key=value")
  std::string with_overrides;  // " with --set k=v ..." of the overrides applied, or ""
  // The file and the overrides, for a message about values that may be either's.
  std::string where() const { return source + with_overrides; }

  // [run]
  double duration = 10;          // simulated time (s)
  double dt = 6e-6;              // time step (s)
  std::uint64_t seed = 1;        // keys every random number (integer, no unit)
  std::string backend = "reference";  // "reference" or "box2d" (name, no unit)
  double dump_interval = 1;      // time between dump frames (s)
  // Time between rows of series.csv (s). Not given in a scenario file: one
  // drive period 1/tray.frequency when the tray is driven, else 0.1 s.
  double series_interval = 0.1;

  // [tray]
  double Lx = 40, Ly = 20;       // length (periodic) and width (walls) (cm)
  double amplitude = 1.2;        // A (cm)
  double frequency = 12;         // nu (Hz)
  // The drive period 1/frequency (s), or 0 when the tray does not move
  // (amplitude or frequency 0).
  double drive_period() const { return amplitude > 0 && frequency > 0 ? 1 / frequency : 0; }

  // [contact]
  double kn = 2e5;               // spring constant (g/s^2)
  double restitution = 0.8;      // e (1)

  // [noise]
  double Gamma = 0.2;            // noise strength (g^2 cm^2 s^-3)
  std::string noise_distribution = "uniform";  // "uniform" (fast, the default) or "gaussian"

  SpeciesSpec big, small;

  // [init]
  std::string init_kind = "mixed";  // "mixed" | "layers" | "file"
  std::string init_file;            // dump file or run folder, for "file"
  std::int64_t init_frame = -1;     // frame of that dump (frame index, 0-based; -1 = last)
  double init_max_overlap = 0;      // overlap / D accepted above ~0.86, where no mixed state is overlap-free (1)

  // [reference]
  double skin = 0.15;            // neighbour-list skin (cm)

  // [box2d]: the Box2D backend; its settings, defaults and units are those
  // of Box2DOptions (physics/box2d/box2d_backend.hpp has the reasons)
  double box2d_dt = 0;   // its time step (s); 0 = chosen from the density
  Box2DOptions box2d;    // iterations, sub-steps, warm starting, seam and walls

  // The time step the selected backend uses (s).
  double backend_dt() const;

  // [video]
  double video_fps = 25;              // frames per second of video.mp4 (1/s)
  double video_speedup = 5;           // simulated seconds per second of video (1)
  double video_pixels_per_cm = 20;    // scale (px/cm), lowered to fit 1920 px
  std::string video_color = "species";  // "species" | "speed"
  std::string video_view = "full";      // "full" | "window" | "fold"
  double video_window_x0 = 0;         // window: left edge (cm)
  double video_window_width = 0;      // window: width (cm); 0 = Lx/4
  std::vector<double> video_snapshots;  // times of PNG snapshots (s)
  bool video_whole_periods = true;    // round the frame interval to whole drive periods (bool)

  // Simulated time between two video frames (s): video_speedup / video_fps,
  // rounded to the nearest whole number (at least 1) of drive periods when
  // the tray is driven and video_whole_periods, so that every frame shows
  // the tray at the same phase.
  double video_frame_interval() const;

  // [checkpoint]
  double checkpoint_interval = 300;   // wall time between checkpoints (s); 0 = none (signals still write one)

  Model model() const;
  // The resolved scenario as TOML, every key present, with units as comments;
  // its header comments name the source and the --set overrides applied.
  std::string to_toml() const;
};

// Numbers as the scenario's messages and files write them.
std::string toml_number(double v);   // the shortest exact text, as a TOML float ("40.0", "6e-6")
std::string short_number(double v);  // four significant digits, for a derived number
std::string limit_number(double v);  // four significant digits rounded down, for a limit to copy

// Parse FILE, apply "key=value" overrides, check every key and value.
// Throws ScenarioError (ScenarioCombinationError when the keys are valid
// one by one but not together; its message names the overrides in play). Warnings (valid but questionable values) go to *warnings.
Scenario load_scenario(const std::string& file, const std::vector<std::string>& overrides,
                       std::vector<std::string>* warnings = nullptr, bool check_files = true);

// Same from TOML text (for tests); `name` stands for the file in messages.
// check_files = false skips the existence check of init.file (for reading
// the resolved scenario of a finished run whose input has moved).
Scenario parse_scenario(const std::string& text, const std::string& name,
                        const std::vector<std::string>& overrides,
                        std::vector<std::string>* warnings = nullptr, bool check_files = true);

}  // namespace trayseg
