#include "sim/config/config_edit.h"

#include <sstream>

#include "sim/config/config_toml.h"

namespace mtp::config {

std::string with_numbers(std::string_view text, const std::filesystem::path& file_name,
                         const std::vector<std::pair<std::string, double>>& values) {
  toml::table root;
  try {
    root = toml::parse(text, file_name.string());
  } catch (const toml::parse_error& e) {
    throw ConfigError(file_name.string() + ": TOML syntax error: " + std::string(e.description()));
  }
  for (const auto& [key, value] : values) {
    toml::table* t = &root;
    std::string_view rest = key;
    for (std::size_t dot = rest.find('.'); dot != std::string_view::npos; dot = rest.find('.')) {
      const std::string part(rest.substr(0, dot));
      rest.remove_prefix(dot + 1);
      if (!t->contains(part)) t->insert(part, toml::table{});
      t = (*t)[part].as_table();
      if (!t) throw ConfigError(file_name.string() + ": key '" + key + "': '" + part + "' is not a table");
    }
    t->insert_or_assign(std::string(rest), value);
  }
  std::ostringstream out;
  out << root << "\n";
  return out.str();
}

}  // namespace mtp::config
