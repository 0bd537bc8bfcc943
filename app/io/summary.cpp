#include "app/io/summary.hpp"

#include "physics/reference/first_half_lanes.hpp"

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <box2d/b2_common.h>
#include <opencv2/core/version.hpp>
#include <toml++/toml.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace trayseg {

namespace fs = std::filesystem;

std::vector<std::pair<std::string, std::string>> library_versions() {
  auto v3 = [](long a, long b, long c) {
    return std::to_string(a) + "." + std::to_string(b) + "." + std::to_string(c);
  };
  return {
      {"box2d", v3(b2_version.major, b2_version.minor, b2_version.revision) +
                    " (b2_version; the Debian 2.4.1 library reports 2.4.0)"},
      {"opencv", CV_VERSION},
      {"eigen", v3(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
      {"tomlplusplus", v3(TOML_LIB_MAJOR, TOML_LIB_MINOR, TOML_LIB_PATCH)},
      {"cli11", CLI11_VERSION},
      {"nlohmann_json", v3(NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR,
                           NLOHMANN_JSON_VERSION_PATCH)},
      {"random123", "Philox4x32-10 (librandom123-dev)"},
      {"highway", simd_library()},
      {"compiler", __VERSION__},
  };
}

nlohmann::ordered_json versions_json() {
  nlohmann::ordered_json v;
  for (const auto& [k, ver] : library_versions()) v[k] = ver;
  return v;
}

void write_json_atomically(const fs::path& file, const nlohmann::ordered_json& j) {
  const fs::path tmp = file.string() + ".tmp";
  write_text_file(tmp, j.dump(2) + "\n");
  fs::rename(tmp, file);
}

nlohmann::ordered_json input_identity(const std::string& scenario_file, const std::vector<std::string>& overrides) {
  std::ifstream in(scenario_file);
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::ordered_json j;
  j["scenario"] = scenario_file;
  j["scenario_text"] = text.str();
  j["set"] = overrides;
  return j;
}

void write_text_file(const fs::path& file, const std::string& text) {
  std::ofstream f(file, std::ios::binary | std::ios::trunc);
  f << text;
  f.flush();
  if (!f) throw std::runtime_error(file.string() + ": write failed");
}

}  // namespace trayseg
