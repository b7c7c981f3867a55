// Document::set (--set table.key=VALUE) and [sweep]'s points: values placed in the document, read and
// checked by the same getters as the file's, located at "--set table.key" or at the sweep's line.
#include <catch2/catch.hpp>

#include <functional>
#include <string>

#include "sim/config/config.h"
#include "sim/config/sweep_config.h"

using Catch::Matchers::Contains;
using mtp::config::ConfigError;
using mtp::config::Document;
using mtp::config::Range;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("A --set option replaces a value of the file and adds one it lacks, tables made as needed",
          "[config]") {
  auto doc = Document::parse("[display]\nrefresh_hz = 90\n", "/x/exp.toml");
  doc->set("display.refresh_hz=120");
  doc->set("tracker.imu.rate_hz=500.5");
  doc->set("display.refresh_hz=144");  // the last one wins
  const auto root = doc->root();
  CHECK(root.table("display").get_double("refresh_hz", 1) == 144.0);
  CHECK(root.table("tracker").table("imu").get_double("rate_hz", 1) == 500.5);
  doc->check_all_used();
  CHECK(doc->as_read()["display"]["refresh_hz"] == 144.0);
}

TEST_CASE("A --set value is checked like the file's, its errors naming --set table.key", "[config]") {
  auto bad_value = [](const std::string& arg) {
    return error_of([&] {
      auto doc = Document::parse("[display]\nrefresh_hz = 90\n", "exp.toml");
      doc->set(arg);
      doc->root().table("display").get_double("refresh_hz", 90, Range{1, 10000});
      doc->check_all_used();
    });
  };
  CHECK_THAT(bad_value("display.refresh_hz=\"fast\""),
             Contains("--set display.refresh_hz: key 'display.refresh_hz': expected a number, got a string"));
  CHECK_THAT(bad_value("display.refresh_hz=0"),
             Contains("--set display.refresh_hz: key 'display.refresh_hz': value 0 is out of range"));
  CHECK_THAT(bad_value("display.refresh_hz=fast"),
             Contains("--set display.refresh_hz: 'fast' is not a TOML value"));
  CHECK_THAT(bad_value("display.refresh_hz=1 2"),
             Contains("--set display.refresh_hz: '1 2' is not a TOML value"));
  CHECK_THAT(
      bad_value("display.refrsh_hz=60"),
      Contains(
          "--set display.refrsh_hz: key 'display.refrsh_hz': unknown key (this table takes: refresh_hz)"));
  CHECK_THAT(bad_value("refresh_hz=60"), Contains("--set refresh_hz: 'refresh_hz' is not a key of a table"));
  CHECK_THAT(
      bad_value("display.refresh_hz.x=60"),
      Contains(
          "--set display.refresh_hz.x: 'display.refresh_hz' is an integer (at exp.toml:2), not a table"));
  CHECK_THAT(bad_value("display.refresh_hz"),
             Contains("--set 'display.refresh_hz': expected table.key=VALUE"));
  CHECK_THAT(bad_value("display..x=1"), Contains("is not a key of a table"));
  // A file's own errors keep their line.
  CHECK_THAT(bad_value("display.vblank_ms=1"),
             Contains("--set display.vblank_ms: key 'display.vblank_ms': unknown key"));
}

TEST_CASE("A path in the file resolves from the file's folder, a path from --set from the working directory",
          "[config]") {
  auto doc =
      Document::parse("[motion]\npath = \"t.csv\"\n[render_cost]\npath = \"m.json\"\n", "/data/exp/a.toml");
  doc->set("render_cost.path=\"local/m.json\"");
  const auto root = doc->root();
  CHECK(root.table("motion").require_path("path") == std::filesystem::path("/data/exp/t.csv"));
  CHECK(root.table("render_cost").require_path("path") == std::filesystem::path("local/m.json"));
  // summary.json's config holds the path as it was written.
  CHECK(doc->as_read()["render_cost"]["path"] == "local/m.json");
}

TEST_CASE("Sweep axes expand to their product, the last axis fastest, in the file's order", "[config]") {
  auto doc = Document::parse(
      "[display]\nrefresh_hz = 90\n[sweep]\nseeds = [3, 1]\n[sweep.axes]\n\"display.refresh_hz\" = [60, "
      "120]\n"
      "app.render_time_ms = [4, 8.5, 11]\n",
      "exp.toml");
  const auto plan = mtp::config::read_sweep(*doc);
  REQUIRE(plan.points.size() == 6);
  CHECK(plan.keys == std::vector<std::string>{"display.refresh_hz", "app.render_time_ms"});
  CHECK(plan.seeds == std::vector<std::uint64_t>{3, 1});
  CHECK(mtp::config::describe(plan.points[0]) == "display.refresh_hz = 60, app.render_time_ms = 4");
  CHECK(mtp::config::describe(plan.points[1]) == "display.refresh_hz = 60, app.render_time_ms = 8.5");
  CHECK(mtp::config::describe(plan.points[5]) == "display.refresh_hz = 120, app.render_time_ms = 11");
  auto point4 = Document::parse(
      "[display]\nrefresh_hz = 90\n[sweep]\nseeds = [3, 1]\n[sweep.axes]\n\"display.refresh_hz\" = [60, "
      "120]\n"
      "app.render_time_ms = [4, 8.5, 11]\n",
      "exp.toml");
  mtp::config::apply_sweep_point(*point4, 4);
  CHECK(point4->root().table("display").get_double("refresh_hz", 1) == 120.0);
  CHECK(point4->root().table("app").get_double("render_time_ms", 1) == 8.5);
  point4->check_all_used();  // [sweep] itself counts as read
  CHECK_FALSE(point4->as_read().contains("sweep"));
}

TEST_CASE(
    "Explicit sweep points are listed in order, and a point's bad value is located at its line in the file",
    "[config]") {
  const std::string text =
      "[display]\nrefresh_hz = 90\n[[sweep.points]]\n\"display.refresh_hz\" = 60\n[[sweep.points]]\n"
      "\"display.refresh_hz\" = \"fast\"\n";
  auto doc = Document::parse(text, "exp.toml");
  const auto plan = mtp::config::read_sweep(*doc);
  REQUIRE(plan.points.size() == 2);
  CHECK(plan.points[1].values[0].shown == "fast");
  auto bad = Document::parse(text, "exp.toml");
  mtp::config::apply_sweep_point(*bad, 1);
  CHECK_THAT(error_of([&] { bad->root().table("display").get_double("refresh_hz", 1); }),
             Contains("exp.toml:6:24: key 'display.refresh_hz': expected a number, got a string"));
}

TEST_CASE("A misshapen [sweep] is an error at its key", "[config]") {
  auto err = [](const std::string& sweep) {
    return error_of([&] {
      auto doc = Document::parse("[display]\nrefresh_hz = 90\n" + sweep, "exp.toml");
      mtp::config::read_sweep(*doc);
    });
  };
  CHECK_THAT(err("[sweep.axes]\n\"display.refresh_hz\" = []\n"),
             Contains("exp.toml:4:1: key 'sweep.axes.display.refresh_hz': empty axis"));
  CHECK_THAT(err("[sweep.axes]\n\"display.refresh_hz\" = 60\n"),
             Contains("key 'sweep.axes.display.refresh_hz': an axis is an array of values, got an integer"));
  CHECK_THAT(err("[sweep.axes]\nrefresh_hz = [60]\n"), Contains("an axis is a key of a table"));
  CHECK_THAT(err("[sweep]\naxis = 1\n"),
             Contains("exp.toml:4:1: key 'sweep.axis': unknown key (this table takes: axes points seeds)"));
  CHECK_THAT(err("[sweep]\nseeds = [1]\n"), Contains("key 'sweep': needs [sweep.axes]"));
  CHECK_THAT(err("[sweep]\nseeds = [1, 1]\n[sweep.axes]\n\"a.b\" = [1]\n"),
             Contains("seed 1 is listed twice"));
  CHECK_THAT(err("[sweep]\nseeds = [-1]\n[sweep.axes]\n\"a.b\" = [1]\n"),
             Contains("a seed is an integer >= 0"));
  CHECK_THAT(err("[sweep.axes]\n\"a.b\" = [1]\n[[sweep.points]]\n\"a.b\" = 1\n"), Contains("not both"));
  std::string six;
  for (char c = 'a'; c < 'g'; ++c) six += std::string("\"t.") + c + "\" = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]\n";
  CHECK_THAT(err("[sweep.axes]\n" + six), Contains("the axes give more than 100000 points"));
}

TEST_CASE("A sweep point's path resolves from the file's folder, as the file's own paths do", "[config]") {
  const std::string text =
      "[render_cost]\npath = \"m.json\"\n[sweep.axes]\n\"render_cost.path\" = [\"a.json\", \"sub/b.json\"]\n";
  auto doc = Document::parse(text, "/data/exp/a.toml");
  mtp::config::apply_sweep_point(*doc, 1);
  CHECK(doc->root().table("render_cost").require_path("path") ==
        std::filesystem::path("/data/exp/sub/b.json"));
  // The same value from --set resolves from the working directory.
  auto set = Document::parse(text, "/data/exp/a.toml");
  set->set("render_cost.path=\"sub/b.json\"");
  CHECK(set->root().table("render_cost").require_path("path") == std::filesystem::path("sub/b.json"));
}
