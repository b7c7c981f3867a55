// The predictor registry: every kind by its name and back, an unknown name naming the known ones, each
// entry's keys the keys its factory reads (under the condition the key tables state), and another kind's
// key an error naming the kinds it applies to. Read through a recording Parameters (recording_parameters.h),
// so nothing here depends on sim/config.
#include <catch2/catch.hpp>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "recording_parameters.h"
#include "tracking/extrapolating_predictor.h"
#include "tracking/predictor_registry.h"

using namespace mtp;
using namespace mtp::tracking;
using Catch::Matchers::Contains;

namespace {

using test::Values;
using Recording = test::RecordingParameters;

std::string error_of(Values values) {
  try {
    read_predictor(Recording(std::move(values)));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("Every registered predictor round-trips from its name to its entry and back", "[tracking]") {
  REQUIRE(predictor_entries().size() == 9);
  for (std::size_t i = 0; i < predictor_entries().size(); ++i) {
    const PredictorEntry& e = predictor_entries()[i];
    INFO(e.name);
    CHECK(static_cast<std::size_t>(e.kind) == i);  // in the enum's order
    CHECK(&predictor_entry(e.name) == &e);
    CHECK(&predictor_entry(e.kind) == &e);
    CHECK(to_string(e.kind) == e.name);
    CHECK(read_predictor(Recording(Values{{"kind", std::string(e.name)}})).kind == e.kind);
    CHECK_FALSE(e.meaning.empty());
  }
}

TEST_CASE("An unknown predictor name is an error naming it and every known one", "[tracking]") {
  try {
    predictor_entry("kalman_gyro");
    FAIL("no error");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    CHECK_THAT(what, Contains("'kalman_gyro'"));
    for (const PredictorEntry& k : predictor_entries()) CHECK_THAT(what, Contains(std::string(k.name)));
  }
}

TEST_CASE("Each predictor's factory reads exactly the keys its entry states, under its kind's condition",
          "[tracking]") {
  for (const PredictorEntry& e : predictor_entries()) {
    INFO(e.name);
    const Recording table(Values{{"kind", std::string(e.name)}});
    const PredictorSetup s = e.create(table);
    REQUIRE(s.make);
    CHECK(s.make() != nullptr);
    std::vector<std::string> keys;
    for (const auto& [k, when] : table.read) keys.push_back(k);
    CHECK(keys == std::vector<std::string>(e.keys.begin(), e.keys.end()));
  }
  // Read as a table: the kind unconditionally, then its keys under the condition the key tables state.
  const Recording cv(Values{{"kind", "constant_acceleration"}});
  read_predictor(cv);
  REQUIRE(cv.read.size() == 5);
  CHECK(cv.read[0] == std::pair<std::string, std::string>{"kind", ""});
  for (std::size_t i = 1; i < cv.read.size(); ++i)
    CHECK(cv.read[i].second == "kind = \"constant_velocity\" or \"constant_acceleration\"");
  const Recording k(Values{{"kind", "kalman"}});
  read_predictor(k);
  CHECK(k.read.back() == std::pair<std::string, std::string>{"use_gyro", "kind = \"kalman\""});
}

TEST_CASE("A key of another predictor kind is an error naming the kinds it applies to", "[tracking]") {
  CHECK(error_of({{"kind", "none"}, {"max_horizon_ms", "10"}}) ==
        "max_horizon_ms: applies only with kind = a predicting kind");
  CHECK(error_of({{"kind", "kalman"}, {"rate", "gyro"}}) ==
        "rate: applies only with kind = \"constant_velocity\" or \"constant_acceleration\"");
  CHECK(error_of({{"kind", "constant_velocity"}, {"alpha", "0.3"}}) ==
        "alpha: applies only with kind = \"double_exponential\"");
  CHECK(error_of({{"kind", "double_exponential"}, {"use_gyro", "true"}}) ==
        "use_gyro: applies only with kind = \"kalman\"");
  CHECK(error_of({{"kind", "alpha_beta_gamma"}, {"theta", "0.5"}, {"max_horizon_ms", "100"}}) == "no error");
}

TEST_CASE("A predictor's setup says whether it is fed the gyro and whether it needs one", "[tracking]") {
  const auto setup = [](Values v) { return read_predictor(Recording(v)).setup; };
  CHECK_FALSE(setup({}).uses_gyro);
  CHECK(setup({{"kind", "constant_velocity"}}).uses_gyro);  // rate = "auto": the gyro where there is one
  CHECK_FALSE(setup({{"kind", "constant_velocity"}}).needs_gyro);
  CHECK(setup({{"kind", "constant_velocity"}, {"rate", "gyro"}}).needs_gyro);
  CHECK_FALSE(setup({{"kind", "constant_acceleration"}, {"rate", "reports"}}).uses_gyro);
  CHECK(setup({{"kind", "kalman"}}).uses_gyro);
  CHECK_FALSE(setup({{"kind", "kalman"}, {"use_gyro", "false"}}).uses_gyro);
  CHECK_FALSE(setup({{"kind", "double_exponential"}}).uses_gyro);
}
