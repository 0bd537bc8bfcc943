// Shared by the LAMMPS tests (test_lammps_peer.cpp, test_export_lammps.cpp):
// quoting, files, `trayseg` with its stderr kept (kStripes, shell, read_text:
// tests/helpers.hpp).
#pragma once

#include "app/studies/lammps_peer.hpp"
#include "tests/helpers.hpp"


#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace trayseg::test {

namespace lammps_fs = std::filesystem;

inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline void write_text(const lammps_fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// The LAMMPS binary: $TRAYSEG_LMP, or lmp on PATH; "" if there is none.
inline std::string lammps_binary() { return accuracy::find_lammps(); }

// `trayseg SUBCOMMAND ARGS`, stderr kept in *err.
inline int trayseg(const std::string& args, const lammps_fs::path& err_file, std::string* err = nullptr) {
  const int rc = shell(std::string(TRAYSEG_BINARY) + " " + args + " 2>" + quote(err_file.string()));
  if (err) *err = read_text(err_file);
  return rc;
}

inline std::string sets(const std::vector<std::string>& overrides) {
  std::string a;
  for (const auto& o : overrides) a += " --set " + quote(o);
  return a;
}

}  // namespace trayseg::test
