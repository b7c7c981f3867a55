// The render cost registry: every kind by its name and back, an unknown name naming the known ones, each
// entry's keys the keys its factory reads (under the condition the key tables state), another kind's key an
// error naming the kinds it applies to, and a kind's file read only when its reading is loaded. Read
// through a recording Parameters (recording_parameters.h), so nothing here depends on sim/config.
#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>
#include <vector>

#include "recording_parameters.h"
#include "sim/pipeline/render_cost_registry.h"

using namespace mtp;
using namespace mtp::sim;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using test::Values;
using Recording = test::RecordingParameters;

namespace {

const RenderCostContext kContext{Duration::ms(5), 1080.0 * 1200.0};

// The keys a kind cannot do without, besides kind.
Values required_for(const RenderCostEntry& e) {
  Values v{{"kind", std::string(e.name)}};
  if (e.kind == RenderCostKind::normal || e.kind == RenderCostKind::log_normal) v["sd_ms"] = "1";
  if (e.kind == RenderCostKind::empirical) v["path"] = "no such frames.csv";
  if (e.kind == RenderCostKind::raster_model) {
    v["path"] = "no such model.json";
    v["triangles"] = "1000";
    v["covered_fraction"] = "0.5";
  }
  return v;
}

RenderCostReading read(const Parameters& t) {
  return read_render_cost(read_render_cost_kind(t), t, kContext);
}

std::string error_of(Values values) {
  try {
    read(Recording(std::move(values)));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("Every registered render cost round-trips from its name to its entry and back", "[pipeline]") {
  REQUIRE(render_cost_entries().size() == 6);
  for (std::size_t i = 0; i < render_cost_entries().size(); ++i) {
    const RenderCostEntry& e = render_cost_entries()[i];
    INFO(e.name);
    CHECK(static_cast<std::size_t>(e.kind) == i);  // in the enum's order
    CHECK(&render_cost_entry(e.name) == &e);
    CHECK(&render_cost_entry(e.kind) == &e);
    CHECK(to_string(e.kind) == e.name);
    CHECK(&read_render_cost_kind(Recording(Values{{"kind", std::string(e.name)}})) == &e);
    CHECK(read(Recording(required_for(e))).kind == e.kind);
    CHECK_FALSE(e.meaning.empty());
  }
  CHECK(read_render_cost_kind(Recording({})).kind == RenderCostKind::fixed);  // kind absent
}

TEST_CASE("An unknown render cost name is an error naming it and every known one", "[pipeline]") {
  try {
    render_cost_entry("gaussian");
    FAIL("no error");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    CHECK_THAT(what, StartsWith("unknown render cost kind 'gaussian'"));
    for (const RenderCostEntry& k : render_cost_entries()) CHECK_THAT(what, Contains(std::string(k.name)));
  }
}

TEST_CASE("Each render cost's factory reads exactly the keys its entry states, under its kind's condition",
          "[pipeline]") {
  for (const RenderCostEntry& e : render_cost_entries()) {
    INFO(e.name);
    const Recording table(required_for(e));
    const RenderCostReading r = e.create(table, kContext);
    REQUIRE(r.load);
    std::vector<std::string> keys;
    for (const auto& [k, when] : table.read) keys.push_back(k);
    CHECK(keys == std::vector<std::string>(e.keys.begin(), e.keys.end()));
  }
  // Read as a table: the kind unconditionally, then its keys under the condition the key tables state.
  const Recording normal(Values{{"kind", "log_normal"}, {"sd_ms", "1"}});
  read(normal);
  REQUIRE(normal.read.size() == 3);
  CHECK(normal.read[0] == std::pair<std::string, std::string>{"kind", ""});
  CHECK(normal.read[1] ==
        std::pair<std::string, std::string>{"sd_ms", "kind = \"normal\" or \"log_normal\""});
  const Recording raster(required_for(render_cost_entry(RenderCostKind::raster_model)));
  read(raster);
  CHECK(raster.read.back() == std::pair<std::string, std::string>{"jitter", "kind = \"raster_model\""});
}

TEST_CASE(
    "A key of another render cost kind is an error naming the kinds it applies to, keys the same "
    "kinds take checked together",
    "[pipeline]") {
  CHECK(error_of({{"sd_ms", "1"}}) == "sd_ms: applies only with kind = \"normal\" or \"log_normal\"");
  CHECK(error_of({{"kind", "normal"}, {"sd_ms", "1"}, {"path", "f.csv"}}) ==
        "path: applies only with kind = \"empirical\" or \"raster_model\"");
  CHECK(error_of({{"kind", "raster_model"}, {"order", "sequence"}}) ==
        "order: applies only with kind = \"empirical\"");
  CHECK(error_of({{"kind", "empirical"}, {"path", "f.csv"}, {"jitter", "1"}}) ==
        "jitter: applies only with kind = \"raster_model\"");
  // The keys only empirical takes are checked before path, which raster_model takes too.
  CHECK(error_of({{"path", "f.csv"}, {"column", "ms"}}) == "column: applies only with kind = \"empirical\"");
  CHECK(error_of({{"kind", "normal"}, {"sd_ms", "1"}, {"min_ms", "5"}}) ==
        "min_ms: must be below [app] render_time_ms (the mean)");
}

TEST_CASE("A render cost's file is read when its reading is loaded, not when its table is read",
          "[pipeline]") {
  for (const RenderCostKind kind : {RenderCostKind::empirical, RenderCostKind::raster_model}) {
    const Recording table(required_for(render_cost_entry(kind)));
    const RenderCostReading r = read(table);  // the file does not exist: no error yet
    CHECK(r.input == table.require_path("path", ""));
    CHECK_THROWS_WITH(r.load(table), StartsWith("path: "));
  }
  // A kind without a file: nothing to read, the factory ready.
  const RenderCostReading fixed = read(Recording({}));
  CHECK(fixed.input.empty());
  CHECK(fixed.load(Recording({}))(7)->mean() == kContext.mean);
  const RenderCostReading normal = read(Recording({{"kind", "normal"}, {"sd_ms", "1"}}));
  CHECK(normal.load(Recording({}))(7)->mean() == kContext.mean);
}
