#include "app/cli/parse.hpp"

#include "app/driver/run.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>

namespace trayseg::cli {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  // d[i][j]: distance between the first i characters of a and the first j of b.
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::string nearest_name(const std::string& word, const std::vector<std::string>& names) {
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  std::string best;
  std::size_t best_d = limit + 1;
  for (const auto& name : names) {
    const std::size_t d = edit_distance(word, name);
    if (d < best_d) {
      best = name;
      best_d = d;
    }
  }
  return best;
}

std::string no_subcommand_message(const std::string& word, const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  if (word.empty()) return "a subcommand is required, one of: " + list + " (trayseg --help describes them)";
  const std::string near = nearest_name(word, names);
  return "'" + word + "' is not a subcommand" + (near.empty() ? "" : " (did you mean " + near + "?)") +
         "; the subcommands are: " + list + " (trayseg --help describes them)";
}

std::optional<int> parse_command_line(CLI::App& app, const std::vector<Subcommand>& commands, int argc,
                                      char** argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    // --help and --version end here with exit 0, as CLI11 prints them.
    if (e.get_exit_code() == 0 || !app.get_subcommands().empty()) {
      // CLI11 prints usage errors; bad command lines are bad input (exit 2).
      const int code = app.exit(e);
      return code == 0 ? kExitOk : kExitBadInput;
    }
    std::string word;
    for (int k = 1; k < argc && word.empty(); ++k)
      if (argv[k][0] != '-') word = argv[k];
    std::vector<std::string> names;
    for (const auto& c : commands) names.push_back(c.app->get_name());
    std::cerr << "error: " << no_subcommand_message(word, names) << "\n";
    return kExitBadInput;
  }
}

}  // namespace trayseg::cli
