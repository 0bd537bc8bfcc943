// libFuzzer target: the scenario parser (app/io/scenario.cpp).
//
// Input: TOML text. Leading lines "#set key=value" (TOML comments) are also
// passed as --set overrides, so that the override path is fuzzed too.
// Oracles: (1) a refusal is a ScenarioError whose message names its origin
// (the file "fuzz.toml" or the "--set ..." item) and says more than that;
// any other exception, crash or hang is a finding. (2) An accepted scenario
// writes a resolved TOML that parses again to the same resolved TOML.
#include "app/io/scenario.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_scenario finding: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sets;
  std::size_t pos = 0;
  while (text.compare(pos, 5, "#set ") == 0 && sets.size() < 8) {
    const std::size_t end = text.find('\n', pos);
    sets.push_back(text.substr(pos + 5, end == std::string::npos ? std::string::npos : end - pos - 5));
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  trayseg::Scenario s;
  try {
    std::vector<std::string> warnings;
    s = trayseg::parse_scenario(text, "fuzz.toml", sets, &warnings, /*check_files=*/false);
  } catch (const trayseg::ScenarioError& e) {
    const std::string msg = e.what();
    const bool named = msg.rfind("fuzz.toml", 0) == 0 || msg.rfind("--set ", 0) == 0;
    if (!named || msg.size() < 20) finding("unclear refusal: '" + msg + "'");
    return 0;
  } catch (const std::exception& e) {
    finding(std::string("not a ScenarioError: ") + e.what());
  }
  const std::string resolved = s.to_toml();
  try {
    const trayseg::Scenario again = trayseg::parse_scenario(resolved, "resolved.toml", {}, nullptr, false);
    const std::string twice = again.to_toml();
    // The header comments name the source file and the overrides; the rest must agree.
    const auto body = [](const std::string& t) { return t.substr(t.find("\n# Units:")); };
    if (body(twice) != body(resolved))
      finding("the resolved scenario does not read back the same:\n" + resolved + "\n---\n" + twice);
  } catch (const std::exception& e) {
    finding(std::string("the resolved scenario is refused: ") + e.what() + "\n" + resolved);
  }
  return 0;
}
