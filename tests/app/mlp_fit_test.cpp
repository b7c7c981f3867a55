// The learned predictor's offline fit (scripts/fit_mlp_predictor.py) as CI runs it: a smoke fit on two
// training recordings, one epoch, which must reproduce byte for byte (seeded, single-threaded) and write a
// header of the shape tracking/mlp_predictor_weights.h, the committed fit, has.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

#include "test_support.h"
#include "tracking/mlp_predictor_weights.h"

using mtp::test::quoted;

TEST_CASE("The learned predictor's smoke fit reproduces byte for byte, in the committed weights' shape",
          "[app]") {
  const auto readme = mtp::test::shared_file("traces/train/README.md");
  if (!readme) return;
  if (std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") != 0) {
    WARN("skipped: /usr/bin/python3 has no numpy (scripts/install-deps.sh installs python3-numpy)");
    return;
  }
  mtp::test::ScratchDir dir("mlp_fit");
  const std::filesystem::path script = mtp::test::source_dir() / "scripts" / "fit_mlp_predictor.py";
  const std::filesystem::path train = readme->parent_path() / "nasrabadi2019" / "Traces";
  std::string text[2];
  for (int run = 0; run < 2; ++run) {
    const auto out = dir.path() / ("w" + std::to_string(run) + ".h");
    const std::string cmd = "/usr/bin/python3 " + quoted(script) + " --smoke --train-dir " + quoted(train) +
                            " --out " + quoted(out) + " >/dev/null 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    text[run] = mtp::test::read_text(out);
  }
  CHECK(text[0] == text[1]);
  const std::string w1 = "kW1[" + std::to_string(mtp::tracking::mlp::kHidden) + "][" +
                         std::to_string(6 * mtp::tracking::mlp::kRates) + "]";
  CHECK_THAT(text[0], Catch::Matchers::Contains(w1));
  CHECK_THAT(text[0],
             Catch::Matchers::Contains("kW2[3][" + std::to_string(mtp::tracking::mlp::kHidden) + "]"));
}
