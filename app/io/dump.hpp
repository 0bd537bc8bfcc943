// Frames in the LAMMPS text dump format (readable by OVITO and by LAMMPS's
// read_dump): ITEM: TIME / TIMESTEP / NUMBER OF ATOMS / BOX BOUNDS pp ff pp /
// ATOMS id type radius x y vx vy, with type 1 = big, 2 = small.
#pragma once

#include "physics/backend.hpp"

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace trayseg {

struct DumpFrame {
  double time = 0;          // simulated time (s); NaN when the file has no ITEM: TIME
  std::uint64_t step = 0;
  double Lx = 0, Ly = 0;    // box (cm)
  DiscState discs;          // in id order; fixed = 0
};

void write_dump_frame(std::ostream& out, double time, std::uint64_t step, double Lx, double Ly,
                      const DiscState& s);
// The same frame as text.
std::string dump_frame_text(double time, std::uint64_t step, double Lx, double Ly, const DiscState& s);

// Reads every frame; throws std::runtime_error naming the file and line.
// Also reads LAMMPS's own dumps (dump custom, as export-lammps writes them):
// columns found by name from the ITEM: ATOMS header (id, type, radius, x, y
// required; vx, vy optional; others ignored), ITEM: TIME optional, an
// ITEM: UNITS line must say cgs; positions are taken relative to the box's
// lower corner and x, when periodic ("pp"), wrapped into [0, Lx).
std::vector<DumpFrame> read_dump(const std::string& path);

}  // namespace trayseg
