// keys_command.cpp: `mtpsim keys [TABLE]`: the experiment file's keys as a Markdown table, from the
// readers themselves (sim/config/key_table.h); README.md's key table is this output.
#include <exception>
#include <iostream>

#include "sim/app/commands.h"
#include "sim/config/key_table.h"

namespace mtp::app {

void add_keys_command(CLI::App& app, int& exit_code) {
  auto table = std::make_shared<std::string>();
  CLI::App* keys = app.add_subcommand(
      "keys", "Print the keys of an experiment file (type, default, allowed values, meaning) as Markdown");
  keys->add_option("table", *table,
                   "Only this TOML table and its sub-tables (e.g. display, motion, tracker.imu)");
  keys->callback([table, &exit_code] {
    try {
      const auto all = sim::experiment_keys();
      if (!table->empty()) {
        const auto tables = sim::key_tables(all);
        bool known = false;
        for (const auto& t : tables) known = known || t == *table || t.rfind(*table + ".", 0) == 0;
        if (!known) {
          std::cerr << "mtpsim: error: keys: no table '" << *table << "' (tables:";
          for (const auto& t : tables) std::cerr << " " << t;
          std::cerr << ")\n";
          exit_code = 2;
          return;
        }
      }
      std::cout << sim::keys_markdown(all, *table);
      exit_code = 0;
    } catch (const std::exception& e) {
      std::cerr << "mtpsim: error: " << e.what() << "\n";
      exit_code = 1;
    }
  });
}

}  // namespace mtp::app
