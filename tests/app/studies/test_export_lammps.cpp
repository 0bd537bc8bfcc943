// `trayseg export-lammps` without LAMMPS: the deck's settings, coefficients
// and key mapping, and the refusals of what LAMMPS cannot run faithfully
// (exit 2, the key named, no folder). The decks run with `lmp`:
// test_lammps_peer.cpp.
#include "app/studies/export_lammps.hpp"
#include "tests/helpers.hpp"
#include "tests/app/studies/lammps_support.hpp"
#include "app/setup/initial_state.hpp"
#include "app/io/scenario.hpp"
#include "app/util/format.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace trayseg::test {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------
// Refusals: exit 2, the key in the message, no folder. No LAMMPS needed.

TEST(LammpsExport, RefusesWhatLammpsCannotRunFaithfully) {
  const fs::path dir = empty_dir("lammps_refuse");
  struct Case {
    std::vector<std::string> sets;
    std::string key;
  };
  const std::vector<Case> cases = {
      {{"noise.distribution=\"gaussian\""}, "noise.distribution"},
      // Box2D's own step would pass the scenario check; the deck integrates springs with run.dt.
      {{"run.backend=\"box2d\"", "run.dt=1e-3"}, "run.dt"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const fs::path out = dir / ("out" + std::to_string(k));
    std::string err;
    const int rc = trayseg("export-lammps " + quote(kStripes) + sets(cases[k].sets) + " --out " +
                               quote(out.string()),
                           dir / "err.txt", &err);
    EXPECT_EQ(rc, 2) << err;
    EXPECT_NE(err.find("'" + cases[k].key + "'"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(out)) << "refused, yet " << out << " exists";
  }
  // Gaussian noise without noise is no noise: accepted.
  {
    const fs::path out = dir / "ok";
    std::string err;
    EXPECT_EQ(trayseg("export-lammps " + quote(kStripes) +
                          sets({"noise.distribution=\"gaussian\"", "noise.Gamma=0", "run.duration=0.01"}) +
                          " --out " + quote(out.string()),
                      dir / "err.txt", &err),
              0)
        << err;
    const std::string script = read_text(out / kLammpsScript);
    EXPECT_NE(script.find("viscous"), std::string::npos);
    EXPECT_EQ(script.find("big langevin"), std::string::npos) << "Gamma = 0 draws no random numbers";
    EXPECT_EQ(script.find("small langevin"), std::string::npos) << "Gamma = 0 draws no random numbers";
  }
  // Discs held fixed (no scenario key makes them yet; the library refuses them).
  Scenario s = load_scenario(kStripes, {"species.big.count=2", "species.small.count=3"});
  DiscState d = build_initial_state(s);
  d.fixed[1] = 1;
  try {
    make_lammps_deck(s, d);
    ADD_FAILURE() << "a fixed disc was exported";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("held fixed"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// The deck: the settings, every coefficient from contact_law.hpp, a
// mapping line for every key it reads, the same bytes from the same input.
TEST(LammpsExport, DeckSettingsAndMapping) {
  const Scenario s = load_scenario(kStripes, {"run.duration=0.05"});
  const DiscState init = build_initial_state(s);
  const LammpsDeck deck = make_lammps_deck(s, init);
  const LammpsDeck again = make_lammps_deck(s, build_initial_state(s));
  EXPECT_EQ(deck.script, again.script);
  EXPECT_EQ(deck.data, again.data);
  for (const char* line : {"\nunits cgs", "\ndimension 2", "\natom_style sphere", "\nboundary p f p",
                           "\nfix flat all enforce2d", "\ntimestep 6e-06", "\nrun 8333"})
    EXPECT_NE(deck.script.find(line), std::string::npos) << line;
  const Model m = s.model();
  auto gamma_text = [](double g) { return exact_number(g); };  // the deck's text of a non-integer
  for (auto [a, b] : {std::pair{0, 0}, std::pair{0, 1}, std::pair{1, 1}}) {
    const double meff = effective_mass(m.species[a].mass, m.species[b].mass);
    const std::string want = "pair_coeff " + std::to_string(a + 1) + " " + std::to_string(b + 1) +
                             " hooke 200000 " + gamma_text(m.pair(a, b).gamma_meff / meff) +
                             " tangential linear_nohistory 0 0 damping mass_velocity";
    EXPECT_NE(deck.script.find(want), std::string::npos) << want;
  }
  EXPECT_NE(deck.script.find("wall/gran granular hooke 200000 " +
                             gamma_text(m.wall(1).gamma_meff / m.species[1].mass)),
            std::string::npos);
  // physics.md: gamma_n m_eff = 44.8 / 10.8 / 7.76 g/s.
  EXPECT_NEAR(m.pair(0, 0).gamma_meff, 44.8, 0.05);
  EXPECT_NEAR(m.pair(0, 1).gamma_meff, 10.8, 0.05);
  EXPECT_NEAR(m.pair(1, 1).gamma_meff, 7.76, 0.01);
  for (const char* key : {"run.duration", "run.dt", "run.seed", "tray.amplitude", "tray.frequency",
                          "contact.kn", "contact.restitution", "noise.Gamma", "species.big.mass",
                          "species.small.drag", "species.small.diameter_sd", "reference.skin"}) {
    const auto at = deck.script.find(std::string("#   ") + key + " = ");
    ASSERT_NE(at, std::string::npos) << key;
    const std::string line = deck.script.substr(at, deck.script.find('\n', at) - at);
    EXPECT_EQ(line.find("(read by trayseg only)"), std::string::npos) << line;
  }
  // fix langevin per species: T = (Gamma/mu)/k_B (K), damp = M/mu (s).
  for (int a = 0; a < 2; ++a) {
    const double T = m.Gamma / m.species[a].drag / kLammpsBoltzmannCgs;
    const std::string want = std::string(a == 0 ? "big" : "small") + " langevin " + gamma_text(T) + " " +
                             gamma_text(T) + " " + gamma_text(m.species[a].mass / m.species[a].drag) + " ";
    EXPECT_NE(deck.script.find(want), std::string::npos) << want;
  }
  // One data line per disc, ids 1..N in disc order, type = species + 1.
  std::istringstream data(deck.data);
  std::string line;
  std::size_t atoms = 0;
  bool in_atoms = false;
  while (std::getline(data, line)) {
    if (line.rfind("Atoms", 0) == 0) { in_atoms = true; continue; }
    if (line.rfind("Velocities", 0) == 0) break;
    if (!in_atoms || line.empty()) continue;
    std::istringstream ls(line);
    std::size_t id;
    int type;
    double diameter, density, x, y;
    ls >> id >> type >> diameter >> density >> x >> y;
    ASSERT_EQ(id, atoms + 1);
    EXPECT_EQ(type, int(init.species[atoms]) + 1);
    EXPECT_EQ(diameter, init.diameter[atoms]);
    EXPECT_EQ(x, init.x[atoms]);
    EXPECT_EQ(y, init.y[atoms]);
    ++atoms;
  }
  EXPECT_EQ(atoms, init.size());
}

}  // namespace
}  // namespace trayseg::test
