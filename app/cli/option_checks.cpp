#include "app/cli/option_checks.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace trayseg::cli {

CLI::Validator positive_real() {
  return CLI::Validator(
      [](std::string& in) -> std::string {
        char* e = nullptr;
        const double v = std::strtod(in.c_str(), &e);
        if (in.empty() || *e != '\0' || !std::isfinite(v)) return "'" + in + "' is not a number";
        return v > 0 ? std::string() : "'" + in + "' must be > 0";
      },
      "> 0");
}

CLI::Validator int_range(long lo, long hi) {
  const std::string allowed = "a whole number from " + std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, allowed](std::string& in) -> std::string {
        char* e = nullptr;
        errno = 0;
        const long v = std::strtol(in.c_str(), &e, 10);
        if (in.empty() || *e != '\0' || errno != 0 || v < lo || v > hi) return "'" + in + "': " + allowed;
        return std::string();
      },
      std::to_string(lo) + ".." + std::to_string(hi));
}

CLI::Validator positive_int() { return int_range(1, 1000000000).description(">= 1"); }

CLI::Option* add_out_option(CLI::App* c, std::string& out, const std::string& what) {
  // No description: the help shows TEXT as before.
  const CLI::Validator not_empty(
      [](std::string& in) -> std::string {
        return in.empty() ? "an empty value names no folder or file: give one, or leave --out out for the default"
                          : std::string();
      },
      "");
  return c->add_option("--out", out, what)->check(not_empty);
}

void off_flag(CLI::App* c, const std::string& name, bool& on, const std::string& what) {
  c->add_flag_callback(name, [&on] { on = false; }, what);
}

}  // namespace trayseg::cli
