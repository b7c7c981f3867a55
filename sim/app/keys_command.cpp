// keys_command.cpp: `mtpsim keys [TABLE | TABLE.KEY] [--format markdown|json]`: the experiment file's
// keys, from the readers themselves (sim/config/key_table.h); README.md's key table is its Markdown output.
#include <exception>
#include <iostream>

#include "sim/app/commands.h"
#include "sim/app/usage_error.h"
#include "sim/config/key_table.h"

namespace mtp::app {

namespace {

struct KeysOptions {
  std::string name;  // a table or TABLE.KEY; "" for all
  std::string format = "markdown";
};

// The error for a name that is neither a table nor a key, with the nearest of either.
void report_unknown(const std::vector<config::KeySpec>& all, const std::string& name) {
  const auto tables = sim::key_tables(all);
  std::vector<std::string> names = tables;
  for (const auto& k : all) names.push_back(k.table + "." + k.key);
  const auto near = nearest_word(name, names);
  std::cerr << "mtpsim: error: keys: no table or key '" << name << "'"
            << (near ? "; did you mean `" + *near + "`?" : "") << " (tables:";
  for (const auto& t : tables) std::cerr << " " << t;
  std::cerr << ")\n";
}

}  // namespace

void add_keys_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<KeysOptions>();
  CLI::App* keys = app.add_subcommand(
      "keys",
      "Print the keys of an experiment file (type, default, allowed values, meaning) as Markdown or JSON");
  keys->add_option("name", opt->name,
                   "Only this TOML table and its sub-tables (e.g. display, motion, tracker.imu), or one key "
                   "(e.g. display.refresh_hz)");
  keys->add_option("--format", opt->format,
                   "markdown (a table, as in README.md) or json (an array of objects)")
      ->check(CLI::IsMember({"markdown", "json"}));
  keys->callback([opt, &exit_code] {
    try {
      const auto all = sim::experiment_keys();
      const auto chosen = opt->name.empty() ? all : sim::keys_named(all, opt->name);
      if (chosen.empty()) {
        report_unknown(all, opt->name);
        exit_code = kUsageExit;
        return;
      }
      std::cout << (opt->format == "json" ? sim::keys_json(chosen) : sim::keys_markdown(chosen));
      exit_code = 0;
    } catch (const std::exception& e) {
      std::cerr << "mtpsim: error: " << e.what() << "\n";
      exit_code = 1;
    }
  });
}

}  // namespace mtp::app
