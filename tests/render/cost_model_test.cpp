#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <random>

#include "render/cost_model.h"
#include "test_support.h"

using namespace mtp::render;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

// Coefficients chosen by hand (ms per unit): the truth the fits must recover.
constexpr std::array<double, kCostTermCount> kTruth1{0.4, 2e-6, 5e-5, 1.2e-4, 8e-6, 4e-6, 3e-6};
constexpr std::array<double, kCostTermCount> kTruth2{0.6, 1.5e-6, 3e-5, 7e-5, 4.5e-6, 2.5e-6, 2e-6};

double truth(const std::array<double, kCostTermCount>& c, const FrameFeatures& f) {
  // Written out term by term, independently of cost_terms().
  return c[0] + c[1] * f.pixels * f.samples + c[2] * f.triangles + c[3] * f.visible_triangles +
         c[4] * f.fragments + c[5] * (f.textured ? f.fragments : 0.0) +
         c[6] * (f.samples == 4 ? f.fragments : 0.0);
}

// A sweep of frames like the bench's: triangle counts, resolutions, MSAA, texturing, coverage.
std::vector<FrameFeatures> sweep(int threads) {
  std::vector<FrameFeatures> out;
  for (double tris : {1e4, 1e5, 1e6})
    for (double pixels : {1080.0 * 1200, 2160.0 * 2160})
      for (int samples : {1, 4})
        for (bool textured : {false, true})
          for (double cover : {0.1, 0.4, 0.7}) {
            FrameFeatures f;
            f.triangles = tris;
            f.visible_triangles = tris * (0.3 + 0.3 * cover);
            f.pixels = pixels;
            f.fragments = pixels * cover;
            f.samples = samples;
            f.textured = textured;
            f.threads = threads;
            out.push_back(f);
          }
  return out;
}

std::vector<CostSample> exact_samples() {
  std::vector<CostSample> s;
  for (const FrameFeatures& f : sweep(1)) s.push_back({f, truth(kTruth1, f)});
  for (const FrameFeatures& f : sweep(2)) s.push_back({f, truth(kTruth2, f)});
  return s;
}

}  // namespace

TEST_CASE("Fitting exact synthetic frame times recovers the coefficients of each thread count", "[render]") {
  const CostModel m = fit_cost_model(exact_samples());
  REQUIRE(m.by_threads.size() == 2);
  CHECK(m.by_threads[0].threads == 1);
  CHECK(m.by_threads[1].threads == 2);
  for (std::size_t k = 0; k < kCostTermCount; ++k) {
    INFO(kCostTermNames[k]);
    CHECK_THAT(m.by_threads[0].coefficients[k], WithinRel(kTruth1[k], 1e-6));
    CHECK_THAT(m.by_threads[1].coefficients[k], WithinRel(kTruth2[k], 1e-6));
  }
  CHECK(m.by_threads[0].fit.rms_ms < 1e-9);
  CHECK_THAT(m.by_threads[0].fit.r_squared, WithinAbs(1.0, 1e-12));
  FrameFeatures f{2e5, 9e4, 1080.0 * 1200, 5e5, 4, true, 2};
  CHECK_THAT(m.predict(f), WithinRel(truth(kTruth2, f), 1e-6));
}

TEST_CASE("Noise on the frame times leaves a residual RMS close to the noise's standard deviation",
          "[render]") {
  const double sigma = GENERATE(0.05, 0.2);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<CostSample> s;
  for (int rep = 0; rep < 20; ++rep)
    for (const FrameFeatures& f : sweep(1)) s.push_back({f, truth(kTruth1, f) + noise(rng)});
  const CostModel m = fit_cost_model(s, CostFitError::absolute);
  const CostResiduals& r = m.by_threads.at(0).fit;
  CHECK(r.samples == s.size());
  // n = 1440 samples, 7 parameters: the RMS is σ·sqrt((n − 7)/n) in expectation, within a few percent.
  CHECK_THAT(r.rms_ms, WithinRel(sigma, 0.06));
  CHECK(r.max_abs_ms > r.rms_ms);
  CHECK(r.r_squared > 0.9);
}

TEST_CASE("Multiplicative noise fitted by relative error leaves a relative RMS close to the noise",
          "[render]") {
  const double sigma = GENERATE(0.02, 0.1);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<CostSample> s;
  for (int rep = 0; rep < 20; ++rep)
    for (const FrameFeatures& f : sweep(2)) s.push_back({f, truth(kTruth2, f) / (1.0 + noise(rng))});
  const CostModel m = fit_cost_model(s);
  const CostResiduals& r = m.by_threads.at(0).fit;
  // (p − t)/t with t = p/(1 + ε) is ε itself: the relative fit is ordinary least squares on rows x/t with
  // residual ε, so the relative RMS is σ·sqrt((n − 7)/n) in expectation.
  CHECK_THAT(r.rms_relative, WithinRel(sigma, 0.06));
  // Unbiased, and 20 repeats per frame: the predictions land far closer to the noise-free truth than one
  // measurement does.
  for (const FrameFeatures& f : sweep(2)) REQUIRE_THAT(m.predict(f), WithinRel(truth(kTruth2, f), sigma / 3));
}

TEST_CASE("Samples that cannot tell two terms apart are refused, naming the thread count", "[render]") {
  std::vector<CostSample> s;
  for (FrameFeatures f : sweep(1)) {
    f.textured = false;  // the textured term is then a column of zeros
    s.push_back({f, truth(kTruth1, f)});
  }
  CHECK_THROWS_WITH(fit_cost_model(s), Contains("1 thread") && Contains("ms_per_textured_fragment"));
  CHECK_THROWS_WITH(fit_cost_model({}), Contains("no samples"));
  const std::vector<CostSample> all = exact_samples();
  const std::vector<CostSample> few(all.begin(), all.begin() + 3);
  CHECK_THROWS_WITH(fit_cost_model(few), Contains("determine only"));
  CHECK_THROWS_WITH(fit_cost_model({{FrameFeatures{}, -1.0}}), Contains("must be positive"));
}

TEST_CASE("A model asked about a thread count it was not fitted for says which counts it has", "[render]") {
  const CostModel m = fit_cost_model(exact_samples());
  FrameFeatures f;
  f.threads = 3;
  CHECK_FALSE(m.has(3));
  CHECK_THROWS_WITH(m.predict(f), Contains("3 threads") && Contains("fitted: 1, 2"));
}

TEST_CASE("A fitted model written as JSON reads back with the same coefficients and residuals", "[render]") {
  mtp::test::ScratchDir dir("cost_model");
  CostModel m = fit_cost_model(exact_samples());
  m.source = "synthetic";
  write_cost_model(dir.path() / "m.json", m);
  const CostModel back = read_cost_model(dir.path() / "m.json");
  CHECK(back.source == "synthetic");
  REQUIRE(back.by_threads.size() == m.by_threads.size());
  for (std::size_t t = 0; t < m.by_threads.size(); ++t) {
    CHECK(back.by_threads[t].threads == m.by_threads[t].threads);
    CHECK(back.by_threads[t].coefficients == m.by_threads[t].coefficients);
    CHECK(back.by_threads[t].fit.samples == m.by_threads[t].fit.samples);
    CHECK(back.by_threads[t].fit.r_squared == m.by_threads[t].fit.r_squared);
    CHECK(back.by_threads[t].fit.rms_relative == m.by_threads[t].fit.rms_relative);
  }
}

TEST_CASE("A malformed coefficients file is refused, naming the file and the field", "[render]") {
  mtp::test::ScratchDir dir("cost_model_bad");
  const auto file = dir.path() / "bad.json";
  const std::string head = R"({"format": "mtpsim raster cost model", "version": 1, "fits": [)";
  std::string all;
  for (std::size_t k = 0; k < kCostTermCount; ++k)
    all += (k ? ", \"" : "\"") + std::string(kCostTermNames[k]) + "\": 1e-6";
  const auto [body, field] = GENERATE_COPY(table<std::string, std::string>({
      {"{\"threads\": 1, \"coefficients\": {\"constant_ms\": 1}}]}",
       "fits[0].coefficients.ms_per_pixel_sample"},
      {"{\"threads\": 1, \"coefficients\": {" + all + ", \"per_quad\": 2}}]}",
       "fits[0].coefficients.per_quad"},
      {"{\"threads\": 0, \"coefficients\": {" + all + "}}]}", "fits[0].threads"},
      {"{\"threads\": 1, \"coefficients\": {" + all + "}}, {\"threads\": 1, \"coefficients\": {" + all +
           "}}]}",
       "fits[1].threads"},
      {"{\"threads\": 1, \"coefficients\": {" + all.substr(0, all.size() - 4) + "\"x\"}}]}",
       "fits[0].coefficients.ms_per_msaa_fragment"},
      {"]}", "fits"},
  }));
  std::ofstream(file) << head << body;
  INFO(head << body);
  CHECK_THROWS_WITH(read_cost_model(file), Contains("bad.json") && Contains("'" + field + "'"));
  std::ofstream(file) << R"({"format": "something else", "version": 1, "fits": []})";
  CHECK_THROWS_WITH(read_cost_model(file), Contains("bad.json") && Contains("'format'"));
  std::ofstream(file) << "{ not json";
  CHECK_THROWS_WITH(read_cost_model(file), Contains("bad.json") && Contains("not JSON"));
  CHECK_THROWS_WITH(read_cost_model(dir.path() / "absent.json"), Contains("absent.json"));
}
