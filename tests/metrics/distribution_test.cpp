#include <catch2/catch.hpp>

#include "sim/metrics/distribution.h"

using namespace mtp::sim;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("Percentiles interpolate between order statistics as numpy's default does", "[metrics]") {
  // numpy.percentile([1..10], [50, 95, 99]) = 5.5, 9.55, 9.91
  std::vector<double> v{10, 9, 8, 7, 6, 5, 4, 3, 2, 1};
  const Distribution d = summarize(v);
  CHECK(d.count == 10);
  CHECK_THAT(d.mean, WithinAbs(5.5, 1e-15));
  CHECK_THAT(d.p50, WithinAbs(5.5, 1e-12));
  CHECK_THAT(d.p95, WithinAbs(9.55, 1e-12));
  CHECK_THAT(d.p99, WithinAbs(9.91, 1e-12));
  CHECK(d.min == 1);
  CHECK(d.max == 10);
  CHECK_THAT(d.stddev, WithinRel(3.0276503540974917, 1e-12));
}

TEST_CASE("The mean of many values stays exact with compensated summation", "[metrics]") {
  std::vector<double> v(1'000'001, 0.1);
  v[0] = 1e8;  // a large value swamps naive summation of the small ones
  const Distribution d = summarize(v);
  CHECK_THAT(d.mean, WithinRel((1e8 + 1e6 * 0.1) / 1'000'001.0, 1e-15));
  CHECK(summarize({}).count == 0);
}
