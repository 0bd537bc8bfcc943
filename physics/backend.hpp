// One interface for every physics backend: create from a Model and an
// initial state, advance, read the state, hold discs fixed.
#pragma once

#include "physics/model/contact_law.hpp"
#include "physics/model/tray_bath.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace trayseg {

// Discs as structure of arrays. Species 0 = big, 1 = small.
struct DiscState {
  std::vector<double> x, y;      // position (cm); x in [0, Lx), y in [0, Ly]
  std::vector<double> vx, vy;    // velocity (cm/s), lab frame
  std::vector<double> diameter;  // D (cm)
  std::vector<std::uint8_t> species;
  std::vector<std::uint8_t> fixed;  // 1: held in place, not integrated

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n) {
    x.resize(n); y.resize(n); vx.resize(n); vy.resize(n);
    diameter.resize(n); species.resize(n); fixed.resize(n);
  }
};

// Resolved physical parameters, shared by all backends. cgs units.
struct Model {
  double Lx = 40;           // periodic tray length (cm)
  double Ly = 20;           // distance between the walls (cm)
  TrayDrive drive;          // amplitude (cm), frequency (Hz)
  double kn = 2e5;          // contact spring constant (g/s^2)
  double restitution = 0.8; // normal restitution e, all pairs and walls (1)
  double Gamma = 0.2;       // noise strength (g^2 cm^2 s^-3)
  NoiseDistribution noise_distribution = NoiseDistribution::Gaussian;  // of the unit-variance variates (no unit)
  double dt = 6e-6;         // time step (s)
  std::uint64_t seed = 1;   // keys every random number (integer, no unit)
  std::array<TrayBath::SpeciesParams, kSpeciesCount> species{{{1.0, 0.28}, {0.03, 0.34}}};  // mass (g), drag (g/s)

  PairCoefficients pair(int a, int b) const {
    return pair_coefficients(kn, restitution, effective_mass(species[a].mass, species[b].mass));
  }
  // A wall, or a disc held fixed, is an infinite mass.
  PairCoefficients wall(int a) const {
    return pair_coefficients(kn, restitution, species[a].mass);
  }
  TrayBath bath() const {
    return TrayBath(drive, species, Gamma, dt, seed, noise_distribution);
  }
};

// The contacts that bound the time step: the pair or wall contact with the
// smallest stability_limit (contact_law.hpp) and the shortest contact time.
struct ContactLimits {
  double stability_limit = 0;   // of the stiffest contact (s)
  std::string stiffest;         // its name: "small-small", "big-wall", ...
  double min_contact_time = 0;  // of the fastest contact (s)
};
inline ContactLimits contact_limits(const Model& m) {
  const char* names[] = {"big", "small"};
  ContactLimits c;
  c.stability_limit = c.min_contact_time = 1e300;
  for (int a = 0; a < kSpeciesCount; ++a)
    for (int b = a; b <= kSpeciesCount; ++b) {  // b = kSpeciesCount: the wall
      const PairCoefficients p = b == kSpeciesCount ? m.wall(a) : m.pair(a, b);
      if (stability_limit(p) < c.stability_limit) {
        c.stability_limit = stability_limit(p);
        c.stiffest = std::string(names[a]) + "-" + (b == kSpeciesCount ? "wall" : names[b]);
      }
      c.min_contact_time = std::min(c.min_contact_time, p.contact_time);
    }
  return c;
}

// Quantities a backend accumulates between two calls of take_diagnostics().
struct Diagnostics {
  double elapsed = 0;        // simulated time covered (s)
  double wall_force_bottom = 0;  // time-averaged normal force on the wall y = 0 (dyn)
  double wall_force_top = 0;     // same on y = Ly (dyn)
  double max_overlap = 0;    // largest overlap / min(D_i, D_j) now (1); walls count with D_i
  std::vector<double> fixed_force_x, fixed_force_y;  // time-averaged force on each fixed disc (dyn), in disc order of fixed_index
  std::vector<std::uint32_t> fixed_index;
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  // Advance by n time steps of Model::dt.
  virtual void advance(std::uint64_t n) = 0;
  virtual std::uint64_t step_count() const = 0;
  // Positions (x wrapped into [0, Lx)) and velocities at the current step.
  virtual void read_state(DiscState& out) const = 0;
  // Hold disc i in place (velocity zero) or release it.
  virtual void set_fixed(std::size_t i, bool fixed) = 0;
  virtual Diagnostics take_diagnostics() = 0;
  virtual const Model& model() const = 0;

  // Checkpoints: the backend's whole dynamic state (step, positions,
  // velocities, forces, accumulators, anything the next step reads) as bytes,
  // and back into a backend created from the same Model and initial state.
  // What a restored backend reproduces is stated by each backend; the
  // reference continues bit-identically. restore() throws
  // std::runtime_error on a blob that does not fit.
  virtual std::vector<std::uint8_t> save() const = 0;
  virtual void restore(const std::vector<std::uint8_t>& blob) = 0;

  // Where the steps' time went, phase by phase, over every advance() since
  // the backend was made: time-stamp counter ticks per step, averaged over
  // the worker threads (a tick is a fixed fraction of a second, not a core
  // cycle). Empty for a backend that does not time its phases.
  struct PhaseTime {
    std::string phase;
    double ticks_per_step = 0;  // (1)
    // Quantiles of one step's time in the phase, where the backend records
    // them (ticks, within 12.5%; all 0 if not): a mean made of rare long
    // steps has a small median.
    double median = 0, p90 = 0, p99 = 0;
  };
  virtual std::vector<PhaseTime> profile() const { return {}; }
  // Worker threads the backend steps with (1 for Box2D; the reference uses
  // at most one per 64 discs). (threads)
  virtual int threads() const { return 1; }

  double time() const { return double(step_count()) * model().dt; }
};

// Little helpers for save()/restore(): raw bytes of trivially copyable
// values and vectors, read back with a bounds check.
class BlobWriter {
 public:
  template <class T> void put(const T& v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  template <class T, class A> void put(const std::vector<T, A>& v) {
    put(std::uint64_t(v.size()));
    const auto* p = reinterpret_cast<const std::uint8_t*>(v.data());
    bytes_.insert(bytes_.end(), p, p + sizeof(T) * v.size());
  }
  std::vector<std::uint8_t> take() { return std::move(bytes_); }

 private:
  std::vector<std::uint8_t> bytes_;
};

class BlobReader {
 public:
  explicit BlobReader(const std::vector<std::uint8_t>& b) : b_(b) {}
  template <class T> void get(T& v) { copy(&v, sizeof(T)); }
  template <class T, class A> void get(std::vector<T, A>& v) {
    std::uint64_t n = 0;
    get(n);
    if (n > (b_.size() - pos_) / sizeof(T)) throw std::runtime_error("checkpoint blob: vector longer than the data");
    v.resize(n);
    copy(v.data(), sizeof(T) * n);
  }
  // Same as get, and the size must equal `n` (a state of another size is refused).
  template <class T, class A> void get_sized(std::vector<T, A>& v, std::size_t n) {
    get(v);
    if (v.size() != n) throw std::runtime_error("checkpoint blob: holds " + std::to_string(v.size()) +
                                                " discs, this backend has " + std::to_string(n));
  }
  void expect_end() const {
    if (pos_ != b_.size()) throw std::runtime_error("checkpoint blob: trailing bytes");
  }

 private:
  void copy(void* dst, std::size_t n) {
    if (n > b_.size() - pos_) throw std::runtime_error("checkpoint blob: truncated");
    if (n) std::memcpy(dst, b_.data() + pos_, n);
    pos_ += n;
  }
  const std::vector<std::uint8_t>& b_;
  std::size_t pos_ = 0;
};

struct BackendOptions {
  int threads = 1;        // worker threads (threads; results do not depend on it)
  double skin = 0.15;     // neighbour-list skin (cm), reference backend
};

std::unique_ptr<Backend> make_reference_backend(const Model& model, const DiscState& init,
                                                const BackendOptions& options);

}  // namespace trayseg
