// Commands run through the shell (gnuplot, LAMMPS's lmp).
#pragma once

#include <string>

namespace trayseg {

// s as one shell word in single quotes (a ' inside becomes '\'').
inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace trayseg
