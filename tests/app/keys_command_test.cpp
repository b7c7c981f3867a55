// Tests of `mtpsim keys` (sim/app/keys_command.cpp) and of README.md's key table, which is its output.
#include <catch2/catch.hpp>

#include <string>

#include <nlohmann/json.hpp>

#include "sim/config/key_table.h"
#include "test_support.h"

using Catch::Matchers::Contains;

TEST_CASE("README.md's key table is exactly what mtpsim keys prints", "[app]") {
  const std::string readme = mtp::test::read_text(mtp::test::source_dir() / "README.md");
  const std::string begin = "<!-- keys:begin", end = "<!-- keys:end -->";
  const auto b = readme.find(begin);
  REQUIRE(b != std::string::npos);
  const auto body = readme.find('\n', b) + 1;
  const auto e = readme.find(end, body);
  REQUIRE(e != std::string::npos);
  const std::string block = readme.substr(body, e - body);
  const std::string generated = mtp::sim::keys_markdown(mtp::sim::experiment_keys());
  INFO(
      "README.md's key table differs from `mtpsim keys`: run scripts/update-readme-keys.sh (after building "
      "mtpsim) and commit README.md");
  CHECK(block == generated);
}

TEST_CASE("mtpsim keys prints one table when named and refuses a table that does not exist", "[app]") {
  const auto all = mtp::test::run_mtpsim("keys");
  REQUIRE(all.exit_code == 0);
  CHECK_THAT(all.output, Contains("| `[display]` | `refresh_hz` | number | `90` |"));
  CHECK_THAT(all.output, Contains("`[tracker.fusion]`"));
  const auto motion = mtp::test::run_mtpsim("keys motion");
  REQUIRE(motion.exit_code == 0);
  CHECK_THAT(motion.output, Contains("`[motion]`"));
  CHECK_THAT(motion.output, Contains("`[motion.generic]`"));
  CHECK(motion.output.find("`[display]`") == std::string::npos);
  const auto bad = mtp::test::run_mtpsim("keys dispaly");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.output,
             Contains("no table or key 'dispaly'; did you mean `display`? (tables: experiment display"));
}

TEST_CASE("mtpsim keys TABLE.KEY prints that key alone", "[app]") {
  const auto r = mtp::test::run_mtpsim("keys display.refresh_hz");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output ==
        "| table | key | type | default | allowed | applies when | meaning |\n|---|---|---|---|---|---|---|\n"
        "| `[display]` | `refresh_hz` | number | `90` | `in [1, 10000]` |  | refresh rate, Hz (exact to 1 "
        "µHz) |\n");
  const auto bad = mtp::test::run_mtpsim("keys display.refresh_hx");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.output,
             Contains("no table or key 'display.refresh_hx'; did you mean `display.refresh_hz`?"));
  const auto far = mtp::test::run_mtpsim("keys zzzzzzzz");
  CHECK(far.exit_code == 2);
  CHECK_THAT(far.output, Contains("no table or key 'zzzzzzzz' (tables: experiment"));
}

TEST_CASE("mtpsim keys --format json lists every key the readers state, field for field", "[app]") {
  const auto all = mtp::sim::experiment_keys();
  const auto r = mtp::test::run_mtpsim("keys --format json");
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.output);
  REQUIRE(j.is_array());
  REQUIRE(j.size() == all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    INFO(all[i].table << "." << all[i].key);
    CHECK(j[i].size() == 7);
    CHECK(j[i].at("table") == all[i].table);
    CHECK(j[i].at("key") == all[i].key);
    CHECK(j[i].at("type") == all[i].type);
    CHECK(j[i].at("default") == all[i].def);
    CHECK(j[i].at("allowed") == all[i].allowed);
    CHECK(j[i].at("applies_when") == all[i].when);
    CHECK(j[i].at("meaning") == all[i].meaning);
  }
  const auto one = mtp::test::run_mtpsim("keys tracker.imu --format json");
  REQUIRE(one.exit_code == 0);
  const auto imu = nlohmann::json::parse(one.output);
  CHECK_FALSE(imu.empty());
  for (const auto& k : imu) CHECK(k.at("table") == "tracker.imu");
  const auto bad = mtp::test::run_mtpsim("keys --format yaml");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.output, Contains("mtpsim: error: keys: --format: yaml not in {markdown,json}"));
}
