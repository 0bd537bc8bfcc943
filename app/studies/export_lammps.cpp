#include "app/studies/export_lammps.hpp"

#include "physics/model/noise.hpp"

#include "app/driver/run.hpp"
#include "app/driver/simulation.hpp"
#include "app/io/output_folder.hpp"
#include "app/setup/initial_state.hpp"
#include "app/util/format.hpp"
#include "physics/model/constants.hpp"
#include "physics/model/contact_law.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

namespace trayseg {

namespace fs = std::filesystem;

namespace {


// The deck's numbers: the shortest text that reads back as exactly v
// (exact_number), but integers in plain digits (200000, not 2e+05).
std::string num(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e15) return format_number(v, "%.0f");
  return exact_number(v);
}

std::string num(std::uint64_t v) { return std::to_string(v); }

// LAMMPS seeds (RanMars wants 1 .. 900000000; fix langevin adds the MPI rank)
// from run.seed: splitmix64, so that nearby seeds give unrelated streams.
std::uint32_t lammps_seed(std::uint64_t seed, int species) {
  const std::uint32_t base = 1 + std::uint32_t(splitmix64(seed) % 400000000ull);
  return base + (species == 0 ? 0u : 450000000u);  // streams of both species never meet
}

// One line of the script: the command and the scenario keys it comes from.
struct Line {
  std::string text;
  std::string keys;  // "" = no scenario key (fixed by the model or by LAMMPS)
  std::string note;
};

class Script {
 public:
  void add(std::string text, std::string keys = "", std::string note = "") {
    lines_.push_back({std::move(text), std::move(keys), std::move(note)});
  }
  void blank() { lines_.push_back({"", "", ""}); }
  void comment(const std::string& c) { lines_.push_back({"# " + c, "", ""}); }
  const std::vector<Line>& lines() const { return lines_; }

  std::string render() const {
    std::ostringstream os;
    for (const Line& l : lines_) {
      std::string t = l.text;
      std::string c;
      if (!l.keys.empty()) c = "<- " + l.keys;
      if (!l.note.empty()) c += (c.empty() ? "" : ": ") + l.note;
      if (!c.empty()) {
        if (t.size() < 52) t.append(52 - t.size(), ' ');
        t += "  # " + c;
      }
      // Trailing blanks would be harmless to LAMMPS but noisy in a diff.
      while (!t.empty() && t.back() == ' ') t.pop_back();
      os << t << "\n";
    }
    return os.str();
  }

 private:
  std::vector<Line> lines_;
};

// The first two words of a command ("fix bath_big", "pair_coeff 1 2").
std::string command_name(const std::string& text) {
  std::istringstream is(text);
  std::string a, b, c;
  is >> a >> b >> c;
  if (a == "pair_coeff" || a == "set") return a + " " + b + " " + c;
  if (a == "fix" || a == "compute" || a == "variable" || a == "dump" || a == "group")
    return a + " " + b;
  return a;
}

std::string key_value(const Scenario& s, const std::string& key) {
  auto sp = [&](const SpeciesSpec& x, const std::string& field) -> std::string {
    if (field == "mass") return num(x.mass);
    if (field == "drag") return num(x.drag);
    if (field == "diameter") return num(x.diameter);
    if (field == "diameter_sd") return num(x.diameter_sd);
    if (field == "area_fraction") return x.area_fraction ? num(*x.area_fraction) : "(not given)";
    if (field == "count") return x.count ? std::to_string(*x.count) : "(not given)";
    return "?";
  };
  if (key.rfind("species.big.", 0) == 0) return sp(s.big, key.substr(12));
  if (key.rfind("species.small.", 0) == 0) return sp(s.small, key.substr(14));
  const std::map<std::string, std::string> v = {
      {"run.duration", num(s.duration)},
      {"run.dt", num(s.dt)},
      {"run.seed", std::to_string(s.seed)},
      {"run.dump_interval", num(s.dump_interval)},
      {"run.series_interval", num(s.series_interval)},
      {"tray.Lx", num(s.Lx)},
      {"tray.Ly", num(s.Ly)},
      {"tray.amplitude", num(s.amplitude)},
      {"tray.frequency", num(s.frequency)},
      {"contact.kn", num(s.kn)},
      {"contact.restitution", num(s.restitution)},
      {"noise.Gamma", num(s.Gamma)},
      {"noise.distribution", "\"" + s.noise_distribution + "\""},
      {"init.kind", "\"" + s.init_kind + "\""},
      {"init.file", "\"" + s.init_file + "\""},
      {"init.frame", std::to_string(s.init_frame)},
      {"init.max_overlap", num(s.init_max_overlap)},
      {"reference.skin", num(s.skin)},
  };
  const auto it = v.find(key);
  return it == v.end() ? "?" : it->second;
}

// Every key the deck reads, in schema order, for the mapping block.
std::vector<std::string> mapped_keys(const Scenario& s) {
  std::vector<std::string> k = {"run.duration", "run.dt", "run.seed", "run.dump_interval",
                                "run.series_interval", "tray.Lx", "tray.Ly", "tray.amplitude",
                                "tray.frequency", "contact.kn", "contact.restitution",
                                "noise.Gamma", "noise.distribution"};
  for (const char* sp : {"big", "small"}) {
    const SpeciesSpec& x = std::string(sp) == "big" ? s.big : s.small;
    const std::string p = std::string("species.") + sp + ".";
    for (const char* f : {"mass", "drag", "diameter", "diameter_sd"}) k.push_back(p + f);
    if (x.area_fraction) k.push_back(p + "area_fraction");
    if (x.count) k.push_back(p + "count");
  }
  k.push_back("init.kind");
  if (s.init_kind == "file") {
    k.push_back("init.file");
    k.push_back("init.frame");
  } else {
    k.push_back("init.max_overlap");
  }
  k.push_back("reference.skin");
  return k;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::istringstream is(text);
  std::string part;
  while (std::getline(is, part, sep)) {
    while (!part.empty() && part.front() == ' ') part.erase(part.begin());
    while (!part.empty() && part.back() == ' ') part.pop_back();
    out.push_back(part);
  }
  return out;
}

// Does the comma-separated list `keys` name `key`? A "*" stands for one part
// of the dotted path ("species.*.mass"), or for the rest when last ("init.*").
bool names_key(const std::string& keys, const std::string& key) {
  const std::vector<std::string> kp = split(key, '.');
  for (const std::string& pattern : split(keys, ',')) {
    const std::vector<std::string> pp = split(pattern, '.');
    bool match = true;
    std::size_t i = 0;
    for (; i < pp.size() && match; ++i) {
      if (pp[i] == "*" && i + 1 == pp.size()) { i = kp.size(); break; }
      match = i < kp.size() && (pp[i] == "*" || pp[i] == kp[i]);
    }
    if (match && i == kp.size() && (pp.size() <= kp.size())) return true;
  }
  return false;
}

// "species.big", "species.small": the scenario table of a species.
std::string species_key(int a) { return std::string("species.") + species_name(a); }

// data.trayseg: ids in disc order, type = species + 1.
std::string data_file(const Scenario& s, const Model& m, const DiscState& init) {
  std::ostringstream d;
  d << "trayseg export-lammps: initial state of " << s.source
    << " (init.kind = " << s.init_kind << "), cgs units; read by in.trayseg\n\n"
    << init.size() << " atoms\n2 atom types\n\n"
    << "0 " << num(s.Lx) << " xlo xhi\n0 " << num(s.Ly) << " ylo yhi\n-0.5 0.5 zlo zhi\n\n"
    << "Atoms # sphere\n\n";
  // Columns: id type diameter density x y z. LAMMPS 29Sep2021 makes the mass
  // density * 4/3 pi r^3 even in 2d (newer versions may use the disc area);
  // the density written here gives M with the sphere rule, and in.trayseg
  // sets every mass explicitly anyway, so all small discs weigh M_s
  // whatever their diameter.
  char buf[256];
  for (std::size_t i = 0; i < init.size(); ++i) {
    const int sp = init.species[i];
    const double r = 0.5 * init.diameter[i];
    const double density = m.species[sp].mass / (4.0 / 3.0 * kPi * r * r * r);
    std::snprintf(buf, sizeof buf, "%zu %d %.17g %.17g %.17g %.17g 0\n", i + 1, sp + 1,
                  init.diameter[i], density, init.x[i], init.y[i]);
    d << buf;
  }
  d << "\nVelocities\n\n";
  for (std::size_t i = 0; i < init.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%zu %.17g %.17g 0 0 0 0\n", i + 1, init.vx[i], init.vy[i]);
    d << buf;
  }
  return d.str();
}

// The script's set-up: units, box, discs, masses, time step, neighbour list.
void add_setup(Script& sc, const Scenario& s, const Model& m) {
  sc.add("units cgs", "", "cm, g, s; forces in dyn, energies in erg");
  sc.add("dimension 2", "", "a monolayer");
  sc.add("atom_style sphere", "", "per-disc radius and mass");
  sc.add("boundary p f p", "tray.Lx, tray.Ly", "periodic along the drive (x), walls in y");
  sc.add("comm_modify vel yes", "", "pair granular needs the velocities of ghost discs");
  sc.add("newton on");
  sc.add(std::string("read_data ") + kLammpsData, "init.*, species.*.diameter, species.*.diameter_sd, "
         "species.*.area_fraction, species.*.count, tray.Lx, tray.Ly, run.seed",
         "the initial state of trayseg's build_initial_state");
  sc.add("group big type 1", "", "species 0");
  sc.add("group small type 2", "", "species 1");
  for (int a = 0; a < kSpeciesCount; ++a)
    sc.add("set type " + std::to_string(a + 1) + " mass " + num(m.species[a].mass), species_key(a) + ".mass",
           "M (g), the same for every disc of the species");
  sc.add("timestep " + num(s.dt), "run.dt", "s (velocity Verlet)");
  sc.add("neighbor " + num(s.skin) + " bin", "reference.skin", "neighbour-list skin (cm)");
  sc.add("neigh_modify delay 0 every 1 check yes", "", "rebuilt when a disc has moved half the skin");
  sc.blank();
}

// Contacts between discs and with the walls, and the integrator.
void add_contacts(Script& sc, const Scenario& s, const Model& m) {
  sc.comment("Contacts, eq. (1): f_n = k_n d - gamma_n m_eff v_n, m_eff = M_i M_j / (M_i + M_j),");
  sc.comment("gamma_n = 2 L w / pi, L = -ln e, w = sqrt(k_n / m_eff) / sqrt(1 + L^2 / pi^2), per pair");
  sc.comment("(physics/model/contact_law.hpp). hooke = linear spring; damping mass_velocity multiplies the");
  sc.comment("coefficient by m_eff; tangential force off (mu = 0); no rotation is integrated.");
  sc.add("pair_style granular");
  for (int a = 0; a < kSpeciesCount; ++a)
    for (int b = a; b < kSpeciesCount; ++b) {
      const double meff = effective_mass(m.species[a].mass, m.species[b].mass);
      const PairCoefficients c = m.pair(a, b);
      sc.add("pair_coeff " + std::to_string(a + 1) + " " + std::to_string(b + 1) + " hooke " +
                 num(c.kn) + " " + num(c.gamma_meff / meff) +
                 " tangential linear_nohistory 0 0 damping mass_velocity",
             "contact.kn, contact.restitution, " + species_key(a) + ".mass" +
                 (a == b ? std::string() : ", " + species_key(b) + ".mass"),
             std::string(species_name(a)) + "-" + species_name(b) + ": gamma_n (1/s) for m_eff = " +
                 num(meff) + " g, t_c = " + num(c.contact_time) + " s");
    }
  sc.blank();
  sc.comment("Walls y = 0 and y = Ly: the same law with the wall as an infinite mass (m_eff = M_i),");
  sc.comment("frictionless; one fix per species (its gamma_n) and wall (its force, for the pressure).");
  for (int a = 0; a < kSpeciesCount; ++a) {
    const PairCoefficients c = m.wall(a);
    const std::string law = " wall/gran granular hooke " + num(c.kn) + " " +
                            num(c.gamma_meff / m.species[a].mass) +
                            " tangential linear_nohistory 0 0 damping mass_velocity yplane ";
    const std::string keys = "contact.kn, contact.restitution, " + species_key(a) + ".mass";
    sc.add("fix wall_" + std::string(species_name(a)) + "_lo " + species_name(a) + law + "0 NULL contacts",
           keys, "y = 0");
    sc.add("fix wall_" + std::string(species_name(a)) + "_hi " + species_name(a) + law + "NULL " +
               num(s.Ly) + " contacts",
           keys + ", tray.Ly", "y = Ly (cm)");
  }
  sc.blank();
  sc.add("fix integrate all nve", "", "velocity Verlet of positions and velocities");
  sc.blank();
}

// Drag and noise (fix langevin, or fix viscous without noise) and the tray's drive.
void add_bath_and_drive(Script& sc, const Scenario& s, const Model& m, const LammpsDeck& deck) {
  const bool noise = s.Gamma > 0;
  const bool drive = s.amplitude > 0 && s.frequency > 0;
  sc.comment("Tray drag and noise, eqs. (2)-(3): M dv/dt = -mu (v - v_tray) + xi, <xi xi> = 2 Gamma delta.");
  if (noise) {
    sc.comment("fix langevin: drag -(M/damp) v and a uniform random force of variance 24 k_B T (M/damp) / dt / 12");
    sc.comment("= 2 Gamma / dt per component with damp = M/mu and k_B T = Gamma/mu; a stream per species,");
    sc.comment("seeded from run.seed (+ the MPI rank): the same statistics as trayseg, not the same bits.");
    for (int a = 0; a < kSpeciesCount; ++a) {
      const double kT = s.Gamma / m.species[a].drag;
      const double T = kT / kLammpsBoltzmannCgs;
      sc.add("fix bath_" + std::string(species_name(a)) + " " + species_name(a) + " langevin " + num(T) +
                 " " + num(T) + " " + num(m.species[a].mass / m.species[a].drag) + " " +
                 std::to_string(a == 0 ? deck.seed_big : deck.seed_small),
             "noise.Gamma, " + species_key(a) + ".mass, " + species_key(a) + ".drag, run.seed",
             "T = (Gamma/mu) / k_B (K) with kT = " + num(kT) + " erg, k_B = " +
                 num(kLammpsBoltzmannCgs) + " erg/K; damp = M/mu (s)");
    }
  } else {
    sc.comment("noise.Gamma = 0: drag alone, fix viscous (no random numbers are drawn).");
    for (int a = 0; a < kSpeciesCount; ++a)
      sc.add("fix bath_" + std::string(species_name(a)) + " " + species_name(a) + " viscous " +
                 num(m.species[a].drag),
             "noise.Gamma, " + species_key(a) + ".drag", "force -mu v, mu (g/s)");
  }
  if (drive) {
    const double w = m.drive.omega(), V = m.drive.amplitude * w;
    sc.add("variable tray_velocity equal " + num(V) + "*sin(" + num(w) + "*time)",
           "tray.amplitude, tray.frequency", "v_tray = A w sin(w t), w = 2 pi nu (cm/s)");
    for (int a = 0; a < kSpeciesCount; ++a) {
      sc.add("variable drive_" + std::string(species_name(a)) + " equal " + num(m.species[a].drag) +
                 "*v_tray_velocity",
             species_key(a) + ".drag", "mu v_tray (dyn)");
      sc.add("fix drive_" + std::string(species_name(a)) + " " + species_name(a) + " addforce v_drive_" +
                 species_name(a) + " 0.0 0.0",
             "tray.amplitude, tray.frequency, " + species_key(a) + ".drag",
             "the drag's pull toward the tray velocity, every step at t = step * dt");
    }
  } else {
    sc.comment("tray.amplitude or tray.frequency is 0: the tray does not move, no addforce.");
  }
  sc.add("fix flat all enforce2d", "", "last fix: no force or velocity along z");
  sc.blank();
}

// The outputs: dump.lammpstrj and series.csv as trayseg run writes them.
// `count`: discs per species.
void add_outputs(Script& sc, const Scenario& s, const LammpsDeck& deck, const std::size_t count[kSpeciesCount]) {
  sc.comment("Outputs, as trayseg run writes them: dump.lammpstrj (type 1 = big, 2 = small) and");
  sc.comment("series.csv (t, ke_big, ke_small, kT_big, kT_small, max_overlap_over_D (not computed");
  sc.comment("here: left empty), wall_pressure = (F_bottom + F_top) / (2 Lx) averaged over each interval).");
  const std::string N = num(deck.series_every);
  for (int a = 0; a < kSpeciesCount; ++a) {
    const std::string n = species_name(a);
    sc.add("compute ke_" + n + " " + n + " ke", "", "sum M v^2 / 2 (erg)");
    sc.add("compute temp_" + n + " " + n + " temp/com", "", "about the species mean velocity");
    sc.add("compute_modify temp_" + n + " extra/dof 0", "",
           "2 N degrees of freedom: k_B T = M <|v - <v>|^2> / 2, trayseg's kT");
  }
  for (int a = 0; a < kSpeciesCount; ++a)
    for (const char* side : {"lo", "hi"}) {
      const std::string id = std::string("wall_") + species_name(a) + "_" + side;
      sc.add("compute " + id + " " + species_name(a) + " reduce sum f_" + id + "[3]", "",
             "y force of that wall on the species (dyn)");
    }
  sc.add("fix wall_average all ave/time 1 " + N + " " + N +
             " c_wall_big_lo c_wall_big_hi c_wall_small_lo c_wall_small_hi",
         "run.series_interval", "mean over every step of each interval");
  sc.add("variable row_t equal time");
  for (int a = 0; a < kSpeciesCount; ++a) {
    const std::string n = species_name(a);
    // An empty species has no temperature; trayseg writes 0 then.
    sc.add("variable row_ke_" + n + " equal " + (count[a] ? "c_ke_" + n : std::string("0")));
    sc.add("variable row_kT_" + n + " equal " +
           (count[a] ? num(kLammpsBoltzmannCgs) + "*c_temp_" + n : std::string("0")),
           "", "erg");
  }
  sc.add("variable row_wall_pressure equal (f_wall_average[1]-f_wall_average[2]+f_wall_average[3]-"
         "f_wall_average[4])/(2*" + num(s.Lx) + ")",
         "tray.Lx", "dyn/cm; the top wall pushes toward -y");
  for (const char* v : {"t", "ke_big", "ke_small", "kT_big", "kT_small", "wall_pressure"})
    sc.add(std::string("variable out_") + v + " format row_" + v + " %.9g");
  sc.add("variable next_row equal (floor(step/" + N + ")+1)*" + N, "run.series_interval",
         "every " + N + " steps");
  sc.add("dump traj all custom " + num(deck.dump_every) + " " + kLammpsDump +
             " id type radius x y vx vy",
         "run.dump_interval", "every " + num(deck.dump_every) + " steps");
  sc.add("dump_modify traj sort id time yes units yes format float %.17g", "",
         "ITEM: TIME, ITEM: UNITS, ids in order, exact numbers");
  const std::uint64_t thermo_every =
      std::max<std::uint64_t>(deck.series_every, deck.steps / 100 / deck.series_every * deck.series_every);
  sc.add("thermo_style custom step time c_ke_big c_ke_small c_temp_big c_temp_small", "",
         "the log (T in K); also makes these computes current at step 0");
  sc.add("thermo " + num(thermo_every));
  sc.add(std::string("print \"t,ke_big,ke_small,kT_big,kT_small,max_overlap_over_D,wall_pressure\" file ") +
             kLammpsSeries + " screen no",
         "", "header of series.csv");
}

// The runs: step 0, the whole series intervals, the shorter last one.
void add_runs(Script& sc, const LammpsDeck& deck) {
  sc.add("run 0", "", "step 0: forces, the first dump frame, the computes for the first row");
  sc.add("fix series all print v_next_row \"${out_t},${out_ke_big},${out_ke_small},${out_kT_big},"
         "${out_kT_small},,${out_wall_pressure}\" append " + std::string(kLammpsSeries) +
             " screen no title ${out_t},${out_ke_big},${out_ke_small},${out_kT_big},${out_kT_small},,",
         "run.series_interval",
         "the title is the t = 0 row (no wall average yet), substituted now");
  // trayseg writes a row every series interval and one at the last step; LAMMPS's
  // averages end at multiples of their length, so the run is cut in two.
  const std::uint64_t whole = deck.steps / deck.series_every * deck.series_every;
  const std::uint64_t rest = deck.steps - whole;
  if (whole > 0)
    sc.add("run " + num(whole), "run.duration, run.dt, run.series_interval",
           rest ? "the whole series intervals of round(duration / dt) = " + num(deck.steps) + " steps"
                : "steps = round(duration / dt)");
  sc.add("unfix series");
  if (rest > 0) {
    sc.add("unfix wall_average", "", "the last, shorter interval:");
    sc.add("fix wall_average all ave/time 1 " + num(rest) + " " + num(deck.steps) +
               " c_wall_big_lo c_wall_big_hi c_wall_small_lo c_wall_small_hi",
           "run.duration, run.series_interval", "mean over its " + num(rest) + " steps");
    sc.add("run " + num(rest), "run.duration, run.dt", "up to step " + num(deck.steps));
    sc.add("print \"${out_t},${out_ke_big},${out_ke_small},${out_kT_big},${out_kT_small},,"
           "${out_wall_pressure}\" append " + std::string(kLammpsSeries) + " screen no",
           "", "the row of the last step");
  }
  if (deck.steps % deck.dump_every != 0) {
    sc.add("undump traj", "", "the last step is no multiple of the dump interval:");
    sc.add(std::string("write_dump all custom ") + kLammpsDump +
               " id type radius x y vx vy modify sort id time yes format float %.17g append yes",
           "run.duration", "the final frame, as trayseg run writes it");
  }
}

// The script's header: the mapping from scenario keys to commands.
std::string mapping_header(const Scenario& s, const DiscState& init, const LammpsDeck& deck, const Script& sc,
                           const std::size_t count[kSpeciesCount]) {
  std::ostringstream head;
  head << "# trayseg export-lammps: " << s.source << " as a LAMMPS input script (GRANULAR package;\n"
       << "# tested with LAMMPS 29Sep2021, Debian 12's lammps).\n"
       << "# The resolved scenario is scenario.toml beside this file.\n"
       << "# Run: lmp -in " << kLammpsScript << "   or   mpirun -np N lmp -in " << kLammpsScript
       << "   (run.sh does either)\n"
       << "# Writes " << kLammpsDump << " and " << kLammpsSeries
       << "; `trayseg render DIR` draws the dump, docs/lammps.md has the rest.\n"
       << "# " << init.size() << " discs (" << count[0] << " big, " << count[1] << " small), "
       << deck.steps << " steps of " << num(s.dt) << " s.\n#\n"
       << "# Scenario key = value -> the commands it sets (each command names its keys at the right):\n";
  for (const std::string& key : mapped_keys(s)) {
    std::vector<std::string> uses;
    for (const Line& l : sc.lines())
      if (!l.keys.empty() && names_key(l.keys, key)) {
        const std::string c = command_name(l.text);
        if (std::find(uses.begin(), uses.end(), c) == uses.end()) uses.push_back(c);
      }
    std::string u;
    for (const auto& c : uses) u += (u.empty() ? "" : "; ") + c;
    if (key == "noise.distribution")
      u = s.Gamma > 0 ? "\"uniform\" = fix langevin's own variates (nothing to set)"
                      : "(no noise: noise.Gamma = 0)";
    if (u.empty()) u = "(read by trayseg only)";
    head << "#   " << key << " = " << key_value(s, key) << " -> " << u << "\n";
  }
  head << "# Not used by the deck: run.backend (the deck replaces the backend), [box2d] (Box2D only),\n"
       << "# [video] (trayseg render reads them from scenario.toml), [checkpoint] (trayseg run's own).\n\n";
  return head.str();
}

// run.sh
std::string run_script() {
  std::ostringstream r;
  r << "#!/bin/sh\n"
    << "# Runs the exported deck in this folder: ./run.sh [N]\n"
    << "#   N = 1 (default): " << "lmp -in " << kLammpsScript << "\n"
    << "#   N > 1:           mpirun -np N lmp -in " << kLammpsScript << "\n"
    << "# LMP=lmp_mpi ./run.sh 4 picks another LAMMPS binary. As root, Open MPI's mpirun also\n"
    << "# needs --allow-run-as-root (or OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1).\n"
    << "set -e\n"
    << "cd \"$(dirname \"$0\")\"\n"
    << "LMP=\"${LMP:-lmp}\"\n"
    << "N=\"${1:-1}\"\n"
    << "if [ \"$N\" -gt 1 ]; then\n"
    << "  exec mpirun -np \"$N\" \"$LMP\" -in " << kLammpsScript << " -log log.lammps\n"
    << "else\n"
    << "  exec \"$LMP\" -in " << kLammpsScript << " -log log.lammps\n"
    << "fi\n";
  return r.str();
}

}  // namespace

void check_lammps_exportable(const Scenario& s, const DiscState& init) {
  const std::string& w = s.source;
  if (s.Gamma > 0 && s.noise_distribution != "uniform")
    throw ScenarioError(w + ": key 'noise.distribution' = \"" + s.noise_distribution +
                        "\": LAMMPS's fix langevin draws uniform variates (unit variance, the same "
                        "as trayseg's \"uniform\") and has no Gaussian option, so the deck would "
                        "run another noise; use noise.distribution = \"uniform\" (or noise.Gamma = 0)");
  // The deck integrates the contact springs with run.dt, whatever run.backend is.
  const ContactLimits cl = contact_limits(s.model());
  const double limit = cl.stability_limit;
  const std::string& stiffest = cl.stiffest;
  if (s.dt > limit)
    throw ScenarioError(w + ": key 'run.dt' = " + num(s.dt) + ": above the stability limit " +
                        num(limit) + " s of the stiffest contact (" + stiffest +
                        "); the LAMMPS deck integrates the contact springs with run.dt" +
                        (s.backend == "reference" ? std::string()
                                                  : " (run.backend = \"" + s.backend + "\" does not change that)"));
  const std::string init_key = s.init_kind == "file" ? "init.file" : "init.kind";
  for (std::size_t i = 0; i < init.size(); ++i) {
    if (init.fixed[i])
      throw ScenarioError(w + ": key '" + init_key + "': disc " + std::to_string(i + 1) +
                          " is held fixed; the LAMMPS deck has no fixed discs (every disc is "
                          "integrated), so it would run another scene");
    if (!(init.y[i] >= 0 && init.y[i] < s.Ly))
      throw ScenarioError(w + ": key '" + init_key + "': disc " + std::to_string(i + 1) +
                          " has its centre at y = " + num(init.y[i]) + " cm, outside 0 <= y < " +
                          num(s.Ly) + " (tray.Ly); LAMMPS's fixed y boundary would lose it");
    if (init.species[i] >= kSpeciesCount)
      throw ScenarioError(w + ": key '" + init_key + "': disc " + std::to_string(i + 1) +
                          " has species " + std::to_string(int(init.species[i])) +
                          "; only 0 (big) and 1 (small) exist");
  }
}

LammpsDeck make_lammps_deck(const Scenario& s, const DiscState& init) {
  check_lammps_exportable(s, init);
  Model m = s.model();
  m.dt = s.dt;  // the deck's step is run.dt (Box2D's step is irrelevant here)
  LammpsDeck deck;
  deck.steps = steps_of(s.duration, s.dt);
  deck.dump_every = std::max<std::uint64_t>(1, steps_of(s.dump_interval, s.dt));
  deck.series_every = std::max<std::uint64_t>(1, steps_of(s.series_interval, s.dt));
  if (s.Gamma > 0) {
    deck.seed_big = lammps_seed(s.seed, 0);
    deck.seed_small = lammps_seed(s.seed, 1);
  }
  std::size_t count[kSpeciesCount] = {0, 0};
  for (std::size_t i = 0; i < init.size(); ++i) ++count[init.species[i]];
  deck.data = data_file(s, m, init);
  Script sc;
  add_setup(sc, s, m);
  add_contacts(sc, s, m);
  add_bath_and_drive(sc, s, m, deck);
  add_outputs(sc, s, deck, count);
  add_runs(sc, deck);
  deck.script = mapping_header(s, init, deck, sc, count) + sc.render();
  deck.run_sh = run_script();
  return deck;
}


int export_lammps_command(const ExportLammpsOptions& o) {
  const fs::path out = o.out.empty() ? fs::path("runs") / ("lammps_" + fs::path(o.scenario).stem().string())
                                     : fs::path(o.out);
  Scenario s;
  DiscState init;
  LammpsDeck deck;
  try {
    s = load_for_output(o.scenario, o.overrides, out, o.force, /*out_given=*/!o.out.empty(),
                        ResourceOptions{1, {}, /*runs=*/false, 0});
    // What can be refused from the scenario alone is refused before the
    // (possibly slow) packing of the initial state.
    check_lammps_exportable(s, DiscState{});
    init = build_initial_state(s);
    deck = make_lammps_deck(s, init);
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
  try {
    fs::create_directories(out);
    auto write = [&](const char* name, const std::string& text) {
      std::ofstream f(out / name, std::ios::binary);
      f << text;
      if (!f) throw std::runtime_error((out / name).string() + ": cannot write");
    };
    write(kLammpsScript, deck.script);
    write(kLammpsData, deck.data);
    write(kLammpsRunScript, deck.run_sh);
    fs::permissions(out / kLammpsRunScript, fs::perms::owner_exec | fs::perms::group_exec |
                                                fs::perms::others_exec, fs::perm_options::add);
    write("scenario.toml", s.to_toml());
    nlohmann::ordered_json j;
    j["scenario"] = s.source;
    j["backend"] = "lammps";
    j["status"] = "exported";
    j["script"] = kLammpsScript;
    j["data"] = kLammpsData;
    j["steps"] = deck.steps;
    j["dt"] = s.dt;
    j["dump_every_steps"] = deck.dump_every;
    j["series_every_steps"] = deck.series_every;
    j["discs"] = init.size();
    j["count_big"] = std::count(init.species.begin(), init.species.end(), 0);
    j["count_small"] = std::count(init.species.begin(), init.species.end(), 1);
    j["area_fraction_big"] = area_fraction(init, 0, s.Lx, s.Ly);
    j["area_fraction_small"] = area_fraction(init, 1, s.Lx, s.Ly);
    j["seed"] = s.seed;
    if (s.Gamma > 0) j["langevin_seeds"] = {deck.seed_big, deck.seed_small};
    write("summary.json", j.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitFailure;
  }
  std::cerr << "wrote " << out.string() << "/{" << kLammpsScript << "," << kLammpsData << ","
            << kLammpsRunScript << ",scenario.toml,summary.json}: " << init.size() << " discs, "
            << deck.steps << " steps; run with: cd " << out.string() << " && lmp -in "
            << kLammpsScript << "\n";
  return kExitOk;
}

}  // namespace trayseg
