#include "sim/config/key_table.h"

#include <algorithm>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "sim/config/experiment_config.h"
#include "sim/config/tracker_registry.h"
#include "sim/pipeline/render_cost_registry.h"
#include "sim/pipeline/render_registry.h"
#include "sim/pipeline/warp_registry.h"
#include "tracking/motion_registry.h"
#include "tracking/predictor_registry.h"
#include "tracking/traces/trace_formats.h"

namespace mtp::sim {

namespace {

// Between them, these documents reach every branch of the readers. The optional tables are present (an
// absent [present] or [tracker] is not read at all); has()-gated keys are given.
constexpr std::string_view kBase =
    "[present]\n[compositor]\n[pacer]\n[beam_racing]\n[tracker]\n[render]\n[output]\n[metrics]\ndepth_m = "
    "1\n[scene]\n";

// What a kind's document needs besides `kind = "..."`: the keys it requires or that open others
// (`before` goes ahead of the kind's table: a capture's or headset's [motion] must state its kind).
struct KindExtras {
  std::string_view table, kind, before, after;
};
constexpr KindExtras kExtras[] = {
    {"render_cost", "normal", "", "sd_ms = 1\n"},
    {"render_cost", "log_normal", "", "sd_ms = 1\n"},
    {"render_cost", "empirical", "", "path = \"frames.csv\"\n"},
    {"render_cost", "raster_model", "",
     "path = \"model.json\"\ntriangles = 100000\ncovered_fraction = 0.5\n"},
    {"motion.format", "nasrabadi", "", "end_s = 1\n"},
    {"tracker", "capture", "[motion]\nkind = \"constant_turn\"\n", "capture = \"c.pcap\"\n"},
    {"tracker", "hid", "[motion]\nkind = \"constant_turn\"\n", ""},
};

// Documents beyond one per kind: the branches a kind's own sub-tables and keys open.
constexpr std::string_view kBranches[] = {
    "[metrics]\nfov_left_deg = -40\nfov_right_deg = 40\nfov_up_deg = 40\nfov_down_deg = -40\n",
    "[motion]\nkind = \"trace\"\nformat = \"generic\"\npath = \"t\"\n[motion.generic]\nquat_order = "
    "\"wxyz\"\n",
    "[motion]\nkind = \"trace\"\nformat = \"generic\"\npath = \"t\"\n[motion.generic]\nrotation = "
    "\"euler\"\n",
    "[tracker]\nkind = \"imu_fusion\"\n[tracker.fusion]\nfilter = \"madgwick\"\n",
    "[compositor]\nwake = \"fraction\"\n",
    "[scene]\npreset = \"benchmark\"\n[scene.photosphere]\npath = \"p.png\"\n[[scene.mesh]]\npath = "
    "\"m.obj\"\ntexture = \"t.png\"\n[[scene.light]]\nkind = \"directional\"\n[[scene.light]]\nkind = "
    "\"point\"\n",
};

const KindExtras* extras_of(std::string_view table, std::string_view kind) {
  for (const KindExtras& e : kExtras)
    if (e.table == table && e.kind == kind) return &e;
  return nullptr;
}

std::string kind_document(std::string_view table, std::string_view key, std::string_view kind) {
  const KindExtras* e = extras_of(table, kind);
  return std::string(e ? e->before : "") + "[" + std::string(table) + "]\n" + std::string(key) + " = \"" +
         std::string(kind) + "\"\n" + std::string(e ? e->after : "");
}

std::string trace_document(std::string_view format) {
  const KindExtras* e = extras_of("motion.format", format);
  return "[motion]\nkind = \"trace\"\nformat = \"" + std::string(format) + "\"\npath = \"t\"\n" +
         std::string(e ? e->after : "");
}

// One document per kind of every registry, then the branches: between them they reach every key.
std::vector<std::string> variants() {
  std::vector<std::string> v{""};
  for (const auto& e : render_cost_entries()) v.push_back(kind_document("render_cost", "kind", e.name));
  for (const auto& e : tracking::predictor_entries()) v.push_back(kind_document("predictor", "kind", e.name));
  for (const auto& e : tracking::motion_entries())
    if (e.kind != tracking::MotionKind::trace) v.push_back(kind_document("motion", "kind", e.name));
  for (const auto& f : tracking::trace_formats()) v.push_back(trace_document(f.name));
  for (const auto& e : tracker_entries()) v.push_back(kind_document("tracker", "kind", e.name));
  for (const auto& e : warp_entries()) v.push_back(kind_document("compositor", "warp", e.name));
  for (const auto& e : render_entries()) v.push_back(kind_document("render", "kind", e.name));
  for (const std::string_view b : kBranches) v.emplace_back(b);
  return v;
}

// The base's tables, minus those a variant writes itself (TOML forbids defining a table twice).
std::string document(std::string_view variant) {
  std::string base;
  std::size_t start = 0;
  while (start < kBase.size()) {
    const std::size_t next = kBase.find("\n[", start);
    const std::size_t end = next == std::string_view::npos ? kBase.size() : next + 1;
    const std::string_view block = kBase.substr(start, end - start);
    const std::string header(block.substr(0, block.find('\n') + 1));
    if (variant.substr(0, header.size()) != header && variant.find("\n" + header) == std::string_view::npos)
      base += block;
    start = end;
  }
  return base + std::string(variant);
}

std::string root_of(const std::string& table) {
  return table.substr(0, table.find('.'));
}

std::string escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string code(std::string_view s) {
  return s.empty() ? std::string() : "`" + escape(s) + "`";
}

}  // namespace

std::vector<config::KeySpec> experiment_keys() {
  config::Schema schema;
  for (const std::string& variant : variants()) {
    const std::string text = document(variant);
    auto doc = config::Document::parse(text, "<stem>.toml");
    doc->record_schema(&schema);
    try {
      read_all_tables(*doc);
    } catch (const config::ConfigError& e) {
      throw std::logic_error("the key tables' document\n" + text + "is refused: " + e.what());
    }
  }
  if (!schema.conflicts().empty()) throw std::logic_error(schema.conflicts().front());
  std::vector<config::KeySpec> keys = schema.keys();
  // Tables in the order they were first asked for, a sub-table after its parent.
  std::vector<std::string> order;
  for (const auto& k : keys)
    if (std::find(order.begin(), order.end(), k.table) == order.end()) order.push_back(k.table);
  auto rank = [&](const std::string& table) {
    const auto root = std::find(order.begin(), order.end(), root_of(table));
    const auto self = std::find(order.begin(), order.end(), table);
    return std::pair{root - order.begin(), self - order.begin()};
  };
  std::stable_sort(keys.begin(), keys.end(), [&](const config::KeySpec& a, const config::KeySpec& b) {
    return rank(a.table) < rank(b.table);
  });
  return keys;
}

std::vector<std::string> key_tables(const std::vector<config::KeySpec>& keys) {
  std::vector<std::string> out;
  for (const auto& k : keys)
    if (out.empty() || out.back() != k.table) out.push_back(k.table);
  return out;
}

std::string keys_markdown(const std::vector<config::KeySpec>& keys, std::string_view table) {
  std::string out =
      "| table | key | type | default | allowed | applies when | meaning |\n|---|---|---|---|---|---|---|\n";
  std::string last;
  for (const auto& k : keys) {
    if (!table.empty() && k.table != table && root_of(k.table) != table) continue;
    const bool word = k.def == "required" || k.def == "none";
    out += "| " + (k.table == last ? std::string() : "`[" + k.table + "]`") + " | `" + k.key + "` | " +
           k.type + " | " + (word ? k.def : code(k.def)) + " | " + code(k.allowed) + " | " + escape(k.when) +
           " | " + escape(k.meaning) + " |\n";
    last = k.table;
  }
  return out;
}

std::vector<config::KeySpec> keys_named(const std::vector<config::KeySpec>& keys, std::string_view name) {
  std::vector<config::KeySpec> out;
  for (const auto& k : keys)
    if (k.table == name || root_of(k.table) == name) out.push_back(k);
  if (!out.empty() || name.empty()) return out;
  const auto dot = name.rfind('.');
  if (dot == std::string_view::npos) return out;
  for (const auto& k : keys)
    if (k.table == name.substr(0, dot) && k.key == name.substr(dot + 1)) out.push_back(k);
  return out;
}

std::string keys_json(const std::vector<config::KeySpec>& keys) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& k : keys)
    out.push_back({{"table", k.table},
                   {"key", k.key},
                   {"type", k.type},
                   {"default", k.def},
                   {"allowed", k.allowed},
                   {"applies_when", k.when},
                   {"meaning", k.meaning}});
  return out.dump(2) + "\n";
}

}  // namespace mtp::sim
