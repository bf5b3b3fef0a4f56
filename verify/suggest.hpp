// "Did you mean": the known name nearest to a mistyped command or option, by
// edit distance (insertions, deletions, substitutions and swaps of adjacent
// characters each cost 1), for the one-line error of a bad command line.
#pragma once

#include <CLI/CLI.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace enrich::cli {

/// Optimal-string-alignment distance between a and b.
inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1])});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

/// The name nearest to `word` when it is close enough to be a typo (distance at
/// most a third of its length, at least 1), else "".
inline std::string nearest(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(1, word.size() / 3) + 1;
  for (const auto& n : names)
    if (const std::size_t dist = edit_distance(word, n); dist < best_d) best = n, best_d = dist;
  return best;
}

inline std::vector<std::string> subcommand_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  return names;
}

/// Long option names ("--engine") of `app` and of the options it inherits.
inline std::vector<std::string> option_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* a = &app; a; a = a->get_parent())
    for (const CLI::Option* o : a->get_options())
      for (const auto& l : o->get_lnames()) names.push_back("--" + l);
  return names;
}

/// Reads argv the way the parser will and names the first word that is not a
/// command of the level it stands at, or an option `--x` that the chosen
/// command does not have, with the nearest known name; "" when argv has none.
inline std::string diagnose(CLI::App& app, int argc, char** argv) {
  CLI::App* level = &app;
  bool command_expected = true;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.rfind("--", 0) == 0 && word.size() > 2) {
      const std::string name = word.substr(0, word.find('='));
      const auto known = option_names(*level);
      if (std::find(known.begin(), known.end(), name) != known.end()) continue;
      const std::string near = nearest(name, known);
      std::string path;
      for (const CLI::App* a = level; a && a->get_parent(); a = a->get_parent())
        path = a->get_name() + (path.empty() ? "" : " " + path);
      return "unknown option " + name + " for 'enrich" + (path.empty() ? "" : " " + path) + "'" +
             (near.empty() ? "" : "; did you mean " + near + "?");
    }
    if (word.empty() || word[0] == '-' || !command_expected) continue;
    const auto names = subcommand_names(*level);
    if (std::find(names.begin(), names.end(), word) != names.end()) {
      level = level->get_subcommand(word);
      command_expected = !subcommand_names(*level).empty();
      continue;
    }
    const std::string near = nearest(word, names);
    return "unknown command '" + word + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?") +
           " (enrich --help lists the commands)";
  }
  return "";
}

}  // namespace enrich::cli
