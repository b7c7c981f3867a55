// main.cpp: the mtpsim command line. Subcommands live in their own files (see commands.h).
#include "sim/app/commands.h"
#include "sim/app/usage_error.h"

int main(int argc, char** argv) {
  CLI::App app{"mtpsim: a discrete-event simulator of motion-to-photon latency in head-mounted displays"};
  app.set_version_flag("--version", std::string("mtpsim ") + MTPSIM_VERSION);
  app.require_subcommand(1);
  int exit_code = 0;
  mtp::app::add_run_command(app, exit_code);
  mtp::app::add_check_command(app, exit_code);
  mtp::app::add_hid_commands(app, exit_code);
  mtp::app::add_keys_command(app, exit_code);
  mtp::app::add_predict_command(app, exit_code);
  mtp::app::add_calibrate_command(app, exit_code);
  mtp::app::add_sweep_commands(app, exit_code);
  mtp::app::add_plot_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return mtp::app::report_parse_error(app, e);  // usage errors exit 2, help and --version 0
  }
  return exit_code;
}
