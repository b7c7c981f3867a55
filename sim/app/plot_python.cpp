#include "sim/app/plot_python.h"

#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <system_error>

namespace mtp::app {

std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::filesystem::path scripts_dir() {
  if (const char* d = std::getenv("MTPSIM_SCRIPTS_DIR")) return d;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = exe.parent_path().parent_path() / "share" / "mtpsim" / "scripts";
    if (std::filesystem::is_directory(installed, ec)) return installed;
  }
  return MTPSIM_SCRIPTS_DIR;
}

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

PythonChoice python_with_matplotlib(const std::vector<Python>& pythons) {
  PythonChoice choice;
  for (const Python& py : pythons) {
    choice.tried += (choice.tried.empty() ? "" : ", ") + py.shown;
    if (std::system((shell_quoted(py.command) + " -c 'import matplotlib' >/dev/null 2>&1").c_str()) != 0) {
      if (py.is_override) choice.passed_over = py.shown;
      continue;
    }
    choice.python = py;
    return choice;
  }
  return choice;
}

bool plot_with_python(const std::string& command, const std::string& script_name,
                      const std::filesystem::path& csv, const std::filesystem::path& png,
                      const std::string& title, const std::vector<Python>& pythons) {
  const std::filesystem::path script = scripts_dir() / script_name;
  if (!std::filesystem::exists(script)) {
    std::cerr << "mtpsim: " << command << ": no plot: " << script.string()
              << " not found (set MTPSIM_SCRIPTS_DIR)\n";
    return false;
  }
  const PythonChoice choice = python_with_matplotlib(pythons);
  if (!choice.python) {
    std::cerr << "mtpsim: " << command << ": no plot: none of " << choice.tried
              << " imports matplotlib (the CSV has the numbers; --python or MTPSIM_PYTHON names another)\n";
    return false;
  }
  const Python& py = *choice.python;
  const std::string cmd = shell_quoted(py.command) + " " + shell_quoted(script.string()) + " " +
                          shell_quoted(csv.string()) + " " + shell_quoted(png.string()) + " " +
                          shell_quoted(title);
  if (std::system(cmd.c_str()) != 0 || !std::filesystem::exists(png)) {
    std::cerr << "mtpsim: " << command << ": no plot: " << script.filename().string() << " failed under "
              << py.shown << "\n";
    return false;
  }
  std::cerr << "mtpsim: " << command << ": plot drawn with " << py.shown
            << (choice.passed_over.empty() ? std::string()
                                           : " (" + choice.passed_over + " cannot import matplotlib)")
            << "\n";
  return true;
}

}  // namespace mtp::app
