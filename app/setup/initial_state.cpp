#include "app/setup/initial_state.hpp"

#include "app/io/dump.hpp"
#include "physics/model/noise.hpp"
#include "physics/setup/packing.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <tuple>

namespace trayseg {

namespace {

// Gaussian diameter, redrawn outside mean +- 3 sd.
double draw_diameter(const CounterRng& rng, const SpeciesSpec& sp, std::uint32_t disc) {
  if (sp.diameter_sd == 0) return sp.diameter;
  for (std::uint64_t attempt = 0;; ++attempt) {
    const Pair2 g = rng.pair(attempt, disc, NoiseStream::InitDiameter, NoiseDistribution::Gaussian);
    if (std::abs(g.x) <= 3.0) return sp.diameter + sp.diameter_sd * g.x;
  }
}

DiscState from_file(const Scenario& s) {
  std::filesystem::path p = s.init_file;
  if (std::filesystem::is_directory(p)) p /= "dump.lammpstrj";
  std::vector<DumpFrame> frames;
  try {
    frames = read_dump(p.string());
  } catch (const std::exception& e) {
    throw ScenarioError(s.where() + ": key 'init.file': " + e.what());
  }
  if (frames.empty()) throw ScenarioError(s.where() + ": key 'init.file': " + p.string() + " holds no frame");
  const std::int64_t k = s.init_frame < 0 ? std::int64_t(frames.size()) - 1 : s.init_frame;
  if (k >= std::int64_t(frames.size()))
    throw ScenarioError(s.where() + ": key 'init.frame' = " + std::to_string(s.init_frame) +
                        ": the dump has frames 0.." + std::to_string(frames.size() - 1));
  const DumpFrame& f = frames[std::size_t(k)];
  if (std::abs(f.Lx - s.Lx) > 1e-9 * s.Lx || std::abs(f.Ly - s.Ly) > 1e-9 * s.Ly)
    throw ScenarioError(s.where() + ": key 'init.file': the dump's tray is " + std::to_string(f.Lx) +
                        " x " + std::to_string(f.Ly) + " cm, the scenario's " + std::to_string(s.Lx) +
                        " x " + std::to_string(s.Ly) + " cm");
  DiscState d = f.discs;
  // An area fraction or count the scenario gives (its own keys, when a run
  // of it is continued) must be the dump's: the dump gives the discs.
  for (const auto& [sp, name, type] : {std::tuple{&s.big, "big", 0}, std::tuple{&s.small, "small", 1}}) {
    if (!sp->area_fraction && !sp->count) continue;
    const std::int64_t want = species_count(*sp, s.Lx, s.Ly);
    const auto have = std::int64_t(std::count(d.species.begin(), d.species.end(), type));
    if (want != have)
      throw ScenarioError(s.where() + ": key 'species." + name + (sp->count ? ".count" : ".area_fraction") +
                          "' = " + (sp->count ? std::to_string(*sp->count) : toml_number(*sp->area_fraction)) +
                          " gives " + std::to_string(want) + " " + name + " discs on this tray, the dump (" +
                          p.string() + ", frame " + std::to_string(k) + ") holds " + std::to_string(have) +
                          "; with init.kind = \"file\" the dump gives the discs: leave the key out or give "
                          "the dump's");
  }
  for (std::size_t i = 0; i < d.size(); ++i) {
    d.x[i] = std::fmod(d.x[i], s.Lx);
    if (d.x[i] < 0) d.x[i] += s.Lx;
  }
  return d;
}
}  // namespace

std::int64_t species_count(const SpeciesSpec& sp, double Lx, double Ly) {
  if (sp.count) return *sp.count;
  return std::llround(sp.area_fraction.value_or(0) * 4 * Lx * Ly / (kPi * sp.mean_square_diameter()));
}

double area_fraction(const DiscState& d, int sp, double Lx, double Ly) {
  double a = 0;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d.species[i] == sp) a += kPi * d.diameter[i] * d.diameter[i] / 4;
  return a / (Lx * Ly);
}

namespace {
// Diameters, species and bands of the scenario's discs, in a packing request.
PackingRequest packing_request(const Scenario& s, DiscState& d) {
  const std::int64_t nb = species_count(s.big, s.Lx, s.Ly);
  const std::int64_t ns = species_count(s.small, s.Lx, s.Ly);
  d.resize(std::size_t(nb + ns));
  const CounterRng rng(s.seed);
  PackingRequest rq;
  rq.Lx = s.Lx;
  rq.Ly = s.Ly;
  rq.seed = s.seed;
  rq.max_overlap = s.init_max_overlap;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const bool big = std::int64_t(i) < nb;
    d.species[i] = big ? 0 : 1;
    d.diameter[i] = draw_diameter(rng, big ? s.big : s.small, std::uint32_t(i));
    d.vx[i] = d.vy[i] = 0;
    d.fixed[i] = 0;
    rq.diameter.push_back(d.diameter[i]);
    if (s.init_kind == "layers") {
      rq.ylo.push_back(big ? 0.0 : 0.5 * s.Ly);
      rq.yhi.push_back(big ? 0.5 * s.Ly : s.Ly);
    } else {
      rq.ylo.push_back(0.0);
      rq.yhi.push_back(s.Ly);
    }
  }
  return rq;
}

void place(const Scenario& s, const PackingRequest& rq, DiscState& d) {
  const PackingResult res = pack_discs(rq);
  if (!res.ok)
    throw ScenarioError(s.where() + ": keys 'species.*.area_fraction': cannot pack " +
                        std::to_string(d.size()) + " discs without overlap (" + res.message + ")" +
                        (s.init_max_overlap > 0 || !rq.fixed.empty()
                             ? std::string()
                             : "; init.max_overlap > 0 (e.g. 0.02) accepts a "
                               "compressed start with small overlaps"));
  d.x = res.x;
  d.y = res.y;
}
}  // namespace

DiscState build_initial_state(const Scenario& s) {
  if (s.init_kind == "file") return from_file(s);
  DiscState d;
  const PackingRequest rq = packing_request(s, d);
  place(s, rq, d);
  return d;
}

DiscState build_fixed_pair_state(const Scenario& s, double gap) {
  if (species_count(s.big, s.Lx, s.Ly) != 2)
    throw ScenarioError(s.where() + ": key 'species.big.count': the fixed-pair scene needs exactly 2 big discs");
  if (s.init_kind != "mixed")
    throw ScenarioError(s.where() + ": key 'init.kind' = \"" + s.init_kind +
                        "\": the fixed-pair scene places its discs itself; use \"mixed\"");
  DiscState d;
  PackingRequest rq = packing_request(s, d);
  const double half = 0.5 * (0.5 * (d.diameter[0] + d.diameter[1]) + gap);  // centre to midpoint (cm)
  if (!(gap >= 0) || 2 * half + d.diameter[0] > s.Lx / 2)
    throw ScenarioError(s.where() + ": gap " + std::to_string(gap) + " cm: must be >= 0 and leave the pair "
                        "shorter than half the tray (" + std::to_string(s.Lx / 2) + " cm)");
  rq.fixed.assign(d.size(), 0);
  rq.x_fixed.assign(d.size(), 0);
  rq.y_fixed.assign(d.size(), 0);
  for (int k = 0; k < 2; ++k) {
    rq.fixed[k] = 1;
    rq.x_fixed[k] = 0.5 * s.Lx + (k == 0 ? -half : half);
    rq.y_fixed[k] = 0.5 * s.Ly;
    d.fixed[k] = 1;
  }
  place(s, rq, d);
  return d;
}

void refuse_initial_state(const Scenario& s, const DiscState& init, const std::string& backend, GuardTrip t) {
  t.cause = s.init_kind == "file" ? "the dump holds it; choose another init.file or init.frame"
                                  : "a defect of the initial packing; please report it";
  throw ScenarioError(s.where() + ": the initial state" +
                      (s.init_kind == "file" ? " (init.file = \"" + s.init_file + "\")" : std::string()) +
                      " is refused: " + describe(t, init, 0, 0.0, backend));
}

void check_initial_state(const Scenario& s, const DiscState& init, const std::string& backend) {
  if (const auto t = check_state(init, s.model(), backend, guard_limits(s.init_max_overlap)))
    refuse_initial_state(s, init, backend, *t);
}

}  // namespace trayseg
