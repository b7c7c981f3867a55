// commands.h: the mtpsim CLI's subcommands, one registration function per command group.
// Models: each command as a CLI11 subcommand whose callback sets `exit_code` (0 success, 1 a runtime
// failure such as a bad config or a lost device, 2 a usage error) and prints its errors to stderr.
// Ignores: what the commands compute (sim/pipeline/experiment.h, sim/app/predict_eval.h).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace mtp::app {

void add_run_command(CLI::App& app, int& exit_code);      // mtpsim run CONFIG [-o DIR] [--seed N] [--set]
void add_check_command(CLI::App& app, int& exit_code);    // mtpsim check CONFIG
void add_hid_commands(CLI::App& app, int& exit_code);     // mtpsim hid list | hid record
void add_keys_command(CLI::App& app, int& exit_code);     // mtpsim keys [TABLE | TABLE.KEY] [--format F]
void add_predict_command(CLI::App& app, int& exit_code);  // mtpsim predict TRACE --format F [...]
void add_calibrate_command(CLI::App& app,
                           int& exit_code);              // mtpsim calibrate LOG --config BASE --fit K=LO:HI
void add_sweep_commands(CLI::App& app, int& exit_code);  // mtpsim sweep CONFIG [...] | merge OUT IN...

// `--set table.key=VALUE` (repeatable), the one syntax of run, check, sweep and predict.
void add_set_option(CLI::App& cmd, std::vector<std::string>& sets);
void add_plot_command(CLI::App& app, int& exit_code);  // mtpsim plot RESULTS_DIR

}  // namespace mtp::app
