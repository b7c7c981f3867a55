#include "sim/app/python_plot.h"

#include <cstdlib>
#include <iostream>

namespace mtp::sim {

namespace {

std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::filesystem::path scripts_dir() {
  if (const char* d = std::getenv("MTPSIM_SCRIPTS_DIR")) return d;
  return MTPSIM_SCRIPTS_DIR;
}

}  // namespace

std::vector<Python> python_candidates(const std::string& option) {
  std::vector<Python> c;
  const char* env = std::getenv("MTPSIM_PYTHON");
  if (!option.empty())
    c.push_back({option, option, true});
  else if (env && *env)
    c.push_back({env, env, true});
  if (c.empty() || c.front().command != "/usr/bin/python3")
    c.push_back({"/usr/bin/python3", "/usr/bin/python3"});
  c.push_back({"python3", "python3 on PATH"});
  return c;
}

bool plot_with_python(const std::string& command, const std::string& script_name,
                      const std::filesystem::path& csv, const std::filesystem::path& png,
                      const std::string& title, const std::vector<Python>& pythons) {
  const std::filesystem::path script = scripts_dir() / script_name;
  if (!std::filesystem::exists(script)) {
    std::cerr << "mtpsim: " + command + ": no plot: " << script.string()
              << " not found (set MTPSIM_SCRIPTS_DIR)\n";
    return false;
  }
  std::string tried, passed_over;
  for (const Python& py : pythons) {
    tried += (tried.empty() ? "" : ", ") + py.shown;
    if (std::system((shell_quoted(py.command) + " -c 'import matplotlib' >/dev/null 2>&1").c_str()) != 0) {
      if (py.is_override) passed_over = py.shown;
      continue;
    }
    const std::string cmd = shell_quoted(py.command) + " " + shell_quoted(script.string()) + " " +
                            shell_quoted(csv.string()) + " " + shell_quoted(png.string()) + " " +
                            shell_quoted(title);
    if (std::system(cmd.c_str()) != 0 || !std::filesystem::exists(png)) {
      std::cerr << "mtpsim: " + command + ": no plot: " << script.filename().string() << " failed under "
                << py.shown << "\n";
      return false;
    }
    std::cerr << "mtpsim: " + command + ": plot drawn with " << py.shown
              << (passed_over.empty() ? std::string() : " (" + passed_over + " cannot import matplotlib)")
              << "\n";
    return true;
  }
  std::cerr << "mtpsim: " + command + ": no plot: none of " << tried
            << " imports matplotlib (the CSV has the numbers; --python or MTPSIM_PYTHON names another)\n";
  return false;
}

}  // namespace mtp::sim
