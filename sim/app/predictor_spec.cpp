#include "sim/app/predictor_spec.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <regex>
#include <stdexcept>
#include <utility>

#include "sim/config/config.h"

namespace mtp::sim {

using tracking::PredictorKind;

namespace {

std::vector<double> steps(double lo, double hi, double step) {
  std::vector<double> v;
  for (int i = 0; lo + i * step <= hi + 1e-9; ++i) v.push_back(std::round((lo + i * step) * 1e6) / 1e6);
  return v;
}

// The key each kind can tune, and its grid (a kind absent here tunes nothing).
const std::vector<Tuning>& tunings() {
  static const std::vector<Tuning> t = {
      {PredictorKind::constant_velocity,
       "adaptive_speed_deg_s",
       "adaptive_deg_s",
       {0, 2, 5, 10, 20, 40, 80},
       TuningScale::log,
       0,
       1e5},
      {PredictorKind::constant_acceleration,
       "adaptive_speed_deg_s",
       "adaptive_deg_s",
       {0, 2, 5, 10, 20, 40, 80},
       TuningScale::log,
       0,
       1e5},
      {PredictorKind::double_exponential, "alpha", "alpha", steps(0.05, 0.99, 0.02), TuningScale::log_odds,
       1e-4, 1 - 1e-4},
      {PredictorKind::alpha_beta_gamma, "theta", "theta", steps(0.05, 0.95, 0.05), TuningScale::log_odds,
       1e-4, 1 - 1e-4},
      {PredictorKind::kalman,
       "accel_noise_deg_s2",
       "accel_noise_deg_s2",
       {10, 30, 100, 300, 1000, 3000, 10000},
       TuningScale::log,
       1e-2,
       5e6},
      {PredictorKind::adaptive_linear,
       "forgetting",
       "forgetting",
       {0.9, 0.95, 0.98, 0.99, 0.995, 0.998, 0.999},
       TuningScale::log_odds,
       0.5,
       1 - 1e-6},
      {PredictorKind::imm,
       "cv_accel_noise_deg_s2",
       "cv_accel_noise_deg_s2",
       {30, 100, 300, 1000, 3000, 10000},
       TuningScale::log,
       1e-2,
       5e6},
  };
  return t;
}

const Tuning* tuning_of(PredictorKind kind) {
  for (const Tuning& t : tunings())
    if (t.kind == kind) return &t;
  return nullptr;
}

// The default list, with the legends the results have always given them.
struct Default {
  const char* spec;
  const char* label;
};
constexpr Default kDefaults[] = {
    {"none", "the newest report, held"},
    {"constant_velocity:rate=reports", "constant velocity, rate from the last two reports"},
    {"constant_acceleration:rate=reports", "constant acceleration, from the last three reports"},
    {"constant_velocity:rate=reports:adaptive_speed_deg_s=tuned",
     "constant velocity from reports, horizon shortened below a tuned speed"},
    {"double_exponential:alpha=tuned", "double exponential smoothing (LaViola 2003), tuned alpha"},
    {"alpha_beta_gamma:theta=tuned",
     "alpha-beta-gamma tracker (a constant-acceleration Kalman filter), tuned theta"},
    {"kalman:use_gyro=false:accel_noise_deg_s2=tuned",
     "error-state Kalman filter on SO(3), orientation reports, tuned acceleration noise"},
    {"kalman:accel_noise_deg_s2=tuned",
     "error-state Kalman filter fusing the (simulated) gyro, tuned acceleration noise"},
    {"constant_velocity:rate=gyro", "constant velocity, rate from the (simulated) gyro"},
    {"constant_acceleration:rate=gyro", "constant acceleration from the last two (simulated) gyro readings"},
};

// The names the variants had before they became keys, and their specs now (for the error that meets one).
constexpr std::pair<const char*, const char*> kFormerNames[] = {
    {"constant_velocity_adaptive", kDefaults[3].spec},
    {"kalman_gyro", kDefaults[7].spec},
    {"constant_velocity_gyro", kDefaults[8].spec},
    {"constant_acceleration_gyro", kDefaults[9].spec},
};

// "a:b:c" as {"a", "b", "c"}.
std::vector<std::string> colon_parts(const std::string& s) {
  std::vector<std::string> parts;
  for (std::size_t b = 0;;) {
    const std::size_t e = s.find(':', b);
    parts.push_back(s.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) return parts;
    b = e + 1;
  }
}

// A value as TOML writes it: a number or a boolean as given, anything else as a string.
std::string toml_value(const std::string& v) {
  static const std::regex number(R"([+-]?[0-9]+(\.[0-9]+)?([eE][+-]?[0-9]+)?)");
  if (v == "true" || v == "false" || std::regex_match(v, number)) return v;
  std::string q = "\"";
  for (const char c : v) q += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
  return q + "\"";
}

// The shortest text that reads back as `v` exactly.
std::string exact(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// The table's errors name the spec alone: the lines and columns after it are those of the text made here.
std::string unlocated(std::string message, const std::string& name) {
  static const std::regex location(R"(:[0-9]+:[0-9]+)");
  for (std::size_t p = message.find(name); p != std::string::npos; p = message.find(name, p + 1)) {
    std::smatch m;
    const std::string rest = message.substr(p + name.size());
    if (std::regex_search(rest, m, location, std::regex_constants::match_continuous))
      message.erase(p + name.size(), static_cast<std::size_t>(m.length(0)));
  }
  return message;
}

// The spec's table read as a run reads [predictor], its tuned key (if any) set to `value`.
tracking::PredictorSetup read_table(const PredictorSpec& spec, double value) {
  const std::string name = "'" + spec.name + "'";
  const std::string text =
      spec.tuning ? spec.table + std::string(spec.tuning->key) + " = " + exact(value) + "\n" : spec.table;
  try {
    auto doc = config::Document::parse(text, name);
    tracking::PredictorSetup setup = tracking::read_predictor(doc->root()).setup;
    doc->check_all_used();
    return setup;
  } catch (const config::ConfigError& e) {
    throw std::invalid_argument(unlocated(e.what(), name));
  }
}

std::string label_of(const std::string& spec, const tracking::PredictorEntry& e,
                     const std::vector<std::string>& settings) {
  for (const Default& d : kDefaults)
    if (spec == d.spec) return d.label;
  std::string label(e.meaning);
  for (const std::string& s : settings) label += ", " + s;
  return label;
}

}  // namespace

tracking::PredictorFactory PredictorSpec::make(double value) const {
  return read_table(*this, value).make;
}

PredictorSpec parse_predictor_spec(const std::string& spec) {
  const std::string name = "'" + spec + "'";
  const std::vector<std::string> parts = colon_parts(spec);
  const tracking::PredictorEntry* entry = nullptr;
  try {
    entry = &tracking::predictor_entry(parts[0]);
  } catch (const std::invalid_argument& e) {
    std::string now;
    for (const auto& [former, spec_now] : kFormerNames)
      if (parts[0] == former) now = std::string("; it is ") + spec_now + " now";
    throw std::invalid_argument(name + ": " + e.what() + now);
  }
  PredictorSpec s;
  s.name = spec;
  s.kind = entry->kind;
  s.table = "kind = \"" + std::string(entry->name) + "\"\n";
  static const std::regex setting(R"(([A-Za-z0-9_]+)=(.+))");
  std::vector<std::string> keys{"kind"};
  for (std::size_t i = 1; i < parts.size(); ++i) {
    std::smatch m;
    if (!std::regex_match(parts[i], m, setting))
      throw std::invalid_argument(name + ": '" + parts[i] + "' is not KEY=VALUE");
    const std::string key = m[1], value = m[2];
    if (std::find(keys.begin(), keys.end(), key) != keys.end())
      throw std::invalid_argument(name + ": key '" + key + "' given twice" +
                                  (key == "kind" ? " (the kind is the spec's first part)" : ""));
    keys.push_back(key);
    if (value != "tuned") {
      s.table += key + " = " + toml_value(value) + "\n";
      continue;
    }
    const Tuning* t = tuning_of(s.kind);
    if (!t || t->key != key)
      throw std::invalid_argument(
          name + ": key '" + key + "' cannot be tuned (" +
          (t ? "kind " + parts[0] + " tunes " + std::string(t->key) : "kind " + parts[0] + " tunes nothing") +
          ")");
    s.tuning = t;
  }
  s.label = label_of(spec, *entry, std::vector<std::string>(parts.begin() + 1, parts.end()));
  // Read once now, so that a bad key or value is an error before any work.
  s.uses_gyro = read_table(s, s.tuning ? s.tuning->grid.front() : 0).uses_gyro;
  return s;
}

const std::vector<std::string>& default_predictor_specs() {
  static const std::vector<std::string> specs = [] {
    std::vector<std::string> v;
    for (const Default& d : kDefaults) v.push_back(d.spec);
    return v;
  }();
  return specs;
}

}  // namespace mtp::sim
