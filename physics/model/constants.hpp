// Numbers and names every part of the model shares.
#pragma once

namespace trayseg {

constexpr double kPi = 3.14159265358979323846;

constexpr int kSpeciesCount = 2;  // 0 = big (b), 1 = small (s)

// "big" or "small": the name of species 0 or 1 in messages, files and LAMMPS groups.
constexpr const char* species_name(int species) { return species == 0 ? "big" : "small"; }

}  // namespace trayseg
