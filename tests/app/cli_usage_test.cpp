// Usage errors (unknown subcommand or option, missing argument or value): `mtpsim: error:`, the nearest
// subcommand or option suggested when one is close, exit 2; help and --version exit 0.
#include <catch2/catch.hpp>

#include <string>

#include "sim/app/usage_error.h"
#include "test_support.h"

using Catch::Matchers::Contains;
using mtp::test::run_mtpsim;

TEST_CASE("The edit distance counts insertions, deletions, substitutions and swaps of neighbours", "[app]") {
  using mtp::app::edit_distance;
  CHECK(edit_distance("", "") == 0);
  CHECK(edit_distance("run", "run") == 0);
  CHECK(edit_distance("", "seed") == 4);
  CHECK(edit_distance("kitten", "sitting") == 3);  // two substitutions and an insertion
  CHECK(edit_distance("rnu", "run") == 1);         // one swap
  CHECK(edit_distance("sed", "seed") == 1);
  CHECK(edit_distance("seed", "sed") == 1);
  // Optimal string alignment edits no substring twice: "ca" -> "abc" is 3 (unrestricted Damerau gives 2).
  CHECK(edit_distance("ca", "abc") == 3);
}

TEST_CASE("The nearest word is suggested only when it is close", "[app]") {
  using mtp::app::nearest_word;
  const std::vector<std::string> commands{"run", "check", "hid", "keys", "predict", "sweep", "merge", "plot"};
  CHECK(nearest_word("rnu", commands) == "run");
  CHECK(nearest_word("swep", commands) == "sweep");
  CHECK(nearest_word("predcit", commands) == "predict");
  CHECK(nearest_word("key", commands) == "keys");
  CHECK_FALSE(nearest_word("xyzzy", commands));
  CHECK_FALSE(nearest_word("calibrate", commands));
  CHECK_FALSE(nearest_word("x", {"h", "o", "q"}));  // one letter changed is every letter changed
  CHECK_FALSE(nearest_word("anything", {}));
  CHECK(nearest_word("sed", {"set", "seed"}) == "set");  // equals: the first
}

TEST_CASE("A misspelt subcommand exits 2 suggesting the nearest one", "[cli]") {
  const auto [args, message] = GENERATE(table<std::string, std::string>(
      {{"rnu", "mtpsim: error: unknown subcommand 'rnu'; did you mean `run`?"},
       {"swep x.toml", "mtpsim: error: unknown subcommand 'swep'; did you mean `sweep`?"},
       {"hid lst", "mtpsim: error: hid: unknown subcommand 'lst'; did you mean `list`?"}}));
  const auto r = run_mtpsim(args);
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains(message));
  CHECK_THAT(r.output, Contains("--help' for its usage"));
}

TEST_CASE("A misspelt option exits 2 suggesting the nearest option of its subcommand", "[cli]") {
  const auto [args, message] = GENERATE(table<std::string, std::string>(
      {{"run --sed 3 X.toml", "mtpsim: error: run: unknown option '--sed'; did you mean `--seed`?"},
       {"run --sed=3 X.toml", "mtpsim: error: run: unknown option '--sed'; did you mean `--seed`?"},
       {"run X.toml --outptu d", "mtpsim: error: run: unknown option '--outptu'; did you mean `--output`?"},
       {"sweep X.toml --shrad 0/2",
        "mtpsim: error: sweep: unknown option '--shrad'; did you mean `--shard`?"},
       {"--verison", "mtpsim: error: unknown option '--verison'; did you mean `--version`?"}}));
  const auto r = run_mtpsim(args);
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains(message));
}

TEST_CASE("A missing argument or option value exits 2 naming what is missing", "[cli]") {
  const auto [args, message] = GENERATE(table<std::string, std::string>(
      {{"run", "mtpsim: error: run: config is required"},
       {"run X.toml --seed", "mtpsim: error: run: --seed: 1 required TEXT missing"},
       {"", "mtpsim: error: a subcommand is required: run, check,"},
       {"hid", "mtpsim: error: hid: a subcommand is required: list, record"},
       {"keys display motion", "mtpsim: error: keys: The following argument was not expected: motion"}}));
  const auto r = run_mtpsim(args);
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains(message));
}

TEST_CASE("A word far from every subcommand or option exits 2 with no suggestion", "[cli]") {
  const auto [args, message] = GENERATE(table<std::string, std::string>(
      {{"xyzzy", "mtpsim: error: unknown subcommand 'xyzzy'\n"},
       {"run --frobnicate X.toml", "mtpsim: error: run: unknown option '--frobnicate'\n"},
       {"run -x X.toml", "mtpsim: error: run: unknown option '-x'\n"}}));
  const auto r = run_mtpsim(args);
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains(message));
  CHECK_THAT(r.output, !Contains("did you mean"));
}

TEST_CASE("Help and --version still exit 0 and print no error", "[cli]") {
  const std::string args = GENERATE("--help", "run --help", "hid record --help", "--version");
  const auto r = run_mtpsim(args);
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output, !Contains("mtpsim: error"));
}
