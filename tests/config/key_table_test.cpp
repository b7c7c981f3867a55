// Tests of sim/config/key_table.h: the key table comes from the readers, and states what they do.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>

#include "display/panel.h"
#include "display/presenter.h"
#include "sim/config/display_config.h"
#include "sim/config/experiment_config.h"
#include "sim/config/key_table.h"
#include "sim/config/tracker_config.h"
#include "sim/pipeline/render_cost_registry.h"
#include "sim/pipeline/render_registry.h"
#include "sim/pipeline/warp.h"
#include "sim/pipeline/warp_registry.h"
#include "test_support.h"
#include "tracking/imu/fusion_filter.h"
#include "tracking/predictor_registry.h"
#include "tracking/traces/pose_history.h"

using namespace mtp;
using config::KeySpec;

namespace {

const KeySpec* find_key(const std::vector<KeySpec>& keys, std::string_view table, std::string_view key,
                        std::string_view when_part = {}) {
  for (const auto& k : keys)
    if (k.table == table && k.key == key && k.when.find(when_part) != std::string::npos) return &k;
  return nullptr;
}

}  // namespace

TEST_CASE("Every key the readers ask for states its type, default and meaning", "[config]") {
  const auto keys = sim::experiment_keys();
  REQUIRE(keys.size() > 100);
  for (const auto& k : keys) {
    INFO("[" << k.table << "] " << k.key << " (" << k.when << "): add the key's meaning as the getter's doc");
    CHECK_FALSE(k.type.empty());
    CHECK_FALSE(k.def.empty());
    CHECK_FALSE(k.meaning.empty());
  }
}

TEST_CASE("The key table states the defaults the readers use and the conditions they read keys under",
          "[config]") {
  const auto keys = sim::experiment_keys();
  // Values as the model notes and headers give them.
  const auto* refresh = find_key(keys, "display", "refresh_hz");
  REQUIRE(refresh);
  CHECK(refresh->def == "90");
  CHECK(refresh->allowed == "in [1, 10000]");
  CHECK(refresh->when.empty());
  const auto* scanout = find_key(keys, "display", "scanout");
  REQUIRE(scanout);
  CHECK(scanout->def == "\"top_to_bottom\"");
  CHECK(scanout->allowed == "top_to_bottom | bottom_to_top | global | left_to_right | rolling");
  const auto* margin = find_key(keys, "compositor", "margin_ms");
  REQUIRE(margin);
  CHECK(margin->allowed == "in (0, period)");
  const auto* imu_latency = find_key(keys, "tracker.imu", "latency_ms");
  REQUIRE(imu_latency);
  CHECK(imu_latency->def == "1");
  const auto* madgwick = find_key(keys, "tracker.fusion", "gain", "madgwick");
  const auto* other = find_key(keys, "tracker.fusion", "gain", "other filters");
  REQUIRE(madgwick);
  REQUIRE(other);
  CHECK(madgwick->def == "0.05");
  CHECK(other->def == "0.5");
  const auto* sd = find_key(keys, "render_cost", "sd_ms");
  REQUIRE(sd);
  CHECK(sd->def == "required");
  CHECK(sd->when == "kind = \"normal\" or \"log_normal\"");
  const auto* axis = find_key(keys, "motion", "axis");
  REQUIRE(axis);
  CHECK(axis->when == "kind = \"constant_turn\" or kind = \"sinusoid\" or kind = \"min_jerk\"");
  const auto* end_s = find_key(keys, "motion", "end_s");
  REQUIRE(end_s);
  CHECK(end_s->def == "none");
  CHECK(end_s->when == "kind = \"trace\"");
  // One key, two kinds, two defaults: two rows.
  CHECK(find_key(keys, "motion", "amplitude_deg", "sinusoid")->def == "20");
  CHECK(find_key(keys, "motion", "amplitude_deg", "min_jerk")->def == "60");
}

TEST_CASE("An empty experiment reads every unconditional key at the default the key table states",
          "[config]") {
  const auto keys = sim::experiment_keys();
  auto doc = config::Document::parse(
      "[present]\n[compositor]\n[pacer]\n[beam_racing]\n[tracker]\n[render]\n[output]\n[scene]\n",
      "<stem>.toml");
  sim::read_all_tables(*doc);
  const nlohmann::json& read = doc->as_read();
  int checked = 0;
  for (const auto& k : keys) {
    if (!k.when.empty() || k.def == "required" || k.def == "none" || k.table.find('.') != std::string::npos)
      continue;
    INFO("[" << k.table << "] " << k.key);
    REQUIRE(read.contains(k.table));
    REQUIRE(read[k.table].contains(k.key));
    const nlohmann::json want = nlohmann::json::parse(k.def), &got = read[k.table][k.key];
    if (want.is_number())
      CHECK(got.get<double>() == Approx(want.get<double>()).epsilon(1e-12));
    else
      CHECK(got == want);
    ++checked;
  }
  CHECK(checked > 30);
}

TEST_CASE("Every key the example experiments use is in the key table", "[config]") {
  const auto keys = sim::experiment_keys();
  std::set<std::pair<std::string, std::string>> listed;
  for (const auto& k : keys) listed.insert({k.table, k.key});
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::source_dir() / "experiments")) {
    if (entry.path().extension() != ".toml") continue;
    INFO(entry.path());
    config::Schema schema;
    auto doc = config::Document::load(entry.path());
    doc->record_schema(&schema);
    sim::read_all_tables(*doc);
    for (const auto& k : schema.keys()) {
      INFO("[" << k.table << "] " << k.key);
      CHECK(listed.count({k.table, k.key}) == 1);
    }
    ++files;
  }
  CHECK(files >= 8);
}

TEST_CASE("Each enum's config names are its to_string names, and the reader takes each of them", "[config]") {
  CHECK(std::string(to_string(display::ScanoutOrder::top_to_bottom)) == "top_to_bottom");
  CHECK(std::string(to_string(display::ScanoutOrder::left_to_right)) == "left_to_right");
  CHECK(std::string(to_string(display::PresentMode::mailbox)) == "mailbox");
  CHECK(std::string(to_string(tracking::FusionFilterKind::gyro_only)) == "gyro_only");
  CHECK(std::string(to_string(tracking::Interpolation::squad)) == "squad");
  CHECK(std::string(to_string(tracking::Extrapolation::constant_velocity)) == "constant_velocity");
  CHECK(std::string(to_string(sim::WarpKind::scanout_blend)) == "scanout_blend");
  CHECK(std::string(to_string(sim::RenderCostKind::log_normal)) == "log_normal");
  CHECK(std::string(to_string(sim::TrackerKind::imu_fusion)) == "imu_fusion");
  // "rolling" is the other name of top_to_bottom.
  for (const auto& [order, name] : display::kScanoutOrderNames) {
    auto doc = config::Document::parse("scanout = \"" + std::string(name) + "\"\n", "x.toml");
    CHECK(sim::read_panel_config(doc->root()).order == order);
  }
  auto doc = config::Document::parse("scanout = \"rolling\"\n", "x.toml");
  CHECK(sim::read_panel_config(doc->root()).order == display::ScanoutOrder::top_to_bottom);
  for (const auto& [mode, name] : display::kPresentModeNames) {
    auto d = config::Document::parse("[present]\nmode = \"" + std::string(name) + "\"\n", "x.toml");
    sim::LoopConfig loop;
    sim::read_presentation_config(d->root(), display::PanelConfig{}, loop);
    CHECK(loop.present_mode == mode);
    CHECK(std::string(to_string(mode)) == name);
  }
}

TEST_CASE("The key table states every key of every registered kind, under its kind's condition", "[config]") {
  // The key tables' documents are one per registry entry: a kind added to a registry reaches
  // `mtpsim keys` and the README without a hand-written document.
  const auto keys = sim::experiment_keys();
  const auto check = [&](std::string_view table, std::string_view kind_key, const auto& entries) {
    for (const auto& e : entries)
      for (const std::string_view key : e.keys) {
        INFO(std::string(table) + " " + std::string(kind_key) + " = " + std::string(e.name) + ": " +
             std::string(key));
        const std::string quoted = "\"" + std::string(e.name) + "\"";
        CHECK(std::any_of(keys.begin(), keys.end(), [&](const KeySpec& k) {
          return k.table == table && k.key == key && k.when.find(std::string(kind_key) + " = ") == 0 &&
                 k.when.find(quoted) != std::string::npos;
        }));
      }
  };
  check("predictor", "kind", tracking::predictor_entries());
  check("render_cost", "kind", sim::render_cost_entries());
  check("compositor", "warp", sim::warp_entries());
  check("render", "kind", sim::render_entries());
}
