// usage_error.cpp: see usage_error.h.
#include "sim/app/usage_error.h"

#include <algorithm>
#include <iostream>

namespace mtp::app {

int edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

std::optional<std::string> nearest_word(const std::string& word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  int best_d = 0;
  for (const auto& c : candidates) {
    const int d = edit_distance(word, c);
    const int allowed = std::max<int>(1, static_cast<int>(std::max(word.size(), c.size()) / 3));
    const bool all_replaced = d >= static_cast<int>(std::min(word.size(), c.size()));  // "x" and "h"
    if (d <= allowed && !all_replaced && (!best || d < best_d)) {
      best = c;
      best_d = d;
    }
  }
  return best;
}

namespace {

// The deepest subcommand the command line reached (`app` itself when none).
const CLI::App& reached(const CLI::App& app) {
  const auto subs = app.get_subcommands();
  return subs.empty() ? app : reached(*subs.back());
}

// "mtpsim hid record" for the subcommand reached.
std::string command_path(const CLI::App& cmd) {
  const CLI::App* parent = cmd.get_parent();
  return parent ? command_path(*parent) + " " + cmd.get_name() : std::string("mtpsim");
}

// The options `cmd` accepts, its own and those of the commands above it, as typed (--seed, -o).
std::vector<std::string> option_names(const CLI::App& cmd) {
  std::vector<std::string> names;
  for (const CLI::App* c = &cmd; c != nullptr; c = c->get_parent()) {
    for (const CLI::Option* o : c->get_options()) {
      for (const auto& l : o->get_lnames()) names.push_back("--" + l);
      for (const auto& s : o->get_snames()) names.push_back("-" + s);
    }
  }
  return names;
}

std::string strip_dashes(const std::string& option) {
  const auto at = option.find_first_not_of('-');
  return at == std::string::npos ? std::string() : option.substr(at);
}
std::vector<std::string> strip_dashes(std::vector<std::string> options) {
  for (auto& o : options) o = strip_dashes(o);
  return options;
}

std::vector<std::string> subcommand_names(const CLI::App& cmd) {
  std::vector<std::string> names;
  for (const CLI::App* s : cmd.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(s->get_name());
  return names;
}

// The words the command line left over, each said as an unknown option or subcommand with the nearest
// known one; empty when none is an unknown option or subcommand (then CLI11's message is the one to say).
std::vector<std::string> unknown_words(const CLI::App& cmd, const std::vector<std::string>& left) {
  std::vector<std::string> lines;
  const auto subcommands = subcommand_names(cmd);
  for (const auto& word : left) {
    const bool option = word.size() > 1 && word[0] == '-';
    if (!option && subcommands.empty()) continue;
    const std::string name = option ? word.substr(0, word.find('=')) : word;
    std::optional<std::string> near;
    if (!option)
      near = nearest_word(name, subcommands);
    else if (const auto bare = nearest_word(strip_dashes(name), strip_dashes(option_names(cmd))))
      near = (bare->size() == 1 ? "-" : "--") + *bare;
    lines.push_back(std::string("unknown ") + (option ? "option" : "subcommand") + " '" + name + "'" +
                    (near ? "; did you mean `" + *near + "`?" : ""));
  }
  return lines;
}

}  // namespace

int report_parse_error(const CLI::App& app, const CLI::ParseError& e) {
  if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
  const CLI::App& cmd = reached(app);
  const std::string path = command_path(cmd);
  const std::string where = &cmd == &app ? "" : path.substr(std::string("mtpsim ").size()) + ": ";
  auto lines = unknown_words(cmd, app.remaining(true));
  if (lines.empty()) lines.push_back(e.what());
  const auto subcommands = subcommand_names(cmd);
  if (lines.back() == "A subcommand is required" && !subcommands.empty())
    lines.back() = "a subcommand is required: " + CLI::detail::join(subcommands, ", ");
  for (const auto& line : lines) std::cerr << "mtpsim: error: " << where << line << "\n";
  std::cerr << "Run '" << path << " --help' for its usage.\n";
  return kUsageExit;
}

}  // namespace mtp::app
