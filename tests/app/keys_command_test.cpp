// Tests of `mtpsim keys` (sim/app/keys_command.cpp) and of README.md's key table, which is its output.
#include <catch2/catch.hpp>

#include <string>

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
  CHECK_THAT(bad.output, Contains("no table 'dispaly' (tables: experiment display"));
}
