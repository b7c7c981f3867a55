// sweep_command.cpp: `mtpsim sweep CONFIG` and `mtpsim merge OUT IN...`.
#include "sim/app/commands.h"

namespace mtp::app {

void add_sweep_commands(CLI::App& /*app*/, int& /*exit_code*/) {}

}  // namespace mtp::app
