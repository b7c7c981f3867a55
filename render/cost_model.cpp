#include "render/cost_model.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "sim/core/input_file.h"

namespace mtp::render {

namespace {

constexpr std::string_view kFormat = "mtpsim raster cost model";
constexpr int kVersion = 1;
// A column whose pivot falls below this fraction of the largest (columns scaled to unit norm) is
// taken as determined by the others: the samples cannot tell its coefficient apart.
constexpr double kRankThreshold = 1e-9;
constexpr std::uintmax_t kMaxFileBytes = 1 << 20;

std::string thread_list(const CostModel& m) {
  std::string s;
  for (const ThreadCost& t : m.by_threads) s += (s.empty() ? "" : ", ") + std::to_string(t.threads);
  return s.empty() ? "none" : s;
}

const ThreadCost* find(const CostModel& m, int threads) {
  for (const ThreadCost& t : m.by_threads)
    if (t.threads == threads) return &t;
  return nullptr;
}

}  // namespace

std::array<double, kCostTermCount> cost_terms(const FrameFeatures& f) {
  std::array<double, kCostTermCount> r{};
  auto set = [&](CostTerm t, double v) { r[static_cast<std::size_t>(t)] = v; };
  set(CostTerm::constant, 1.0);
  set(CostTerm::pixel_samples, f.pixels * f.samples);
  set(CostTerm::triangles, f.triangles);
  set(CostTerm::visible_triangles, f.visible_triangles);
  set(CostTerm::fragments, f.fragments);
  set(CostTerm::textured_fragments, f.textured ? f.fragments : 0.0);
  set(CostTerm::msaa_fragments, f.samples > 1 ? f.fragments : 0.0);
  return r;
}

bool CostModel::has(int threads) const {
  return find(*this, threads) != nullptr;
}

double CostModel::predict(const FrameFeatures& features) const {
  const ThreadCost* t = find(*this, features.threads);
  if (!t)
    throw std::invalid_argument("cost model: no coefficients for " + std::to_string(features.threads) +
                                " threads (fitted: " + thread_list(*this) + ")");
  const auto x = cost_terms(features);
  double ms = 0;
  for (std::size_t i = 0; i < kCostTermCount; ++i) ms += t->coefficients[i] * x[i];
  return ms;
}

CostResiduals cost_residuals(const CostModel& model, const std::vector<CostSample>& samples) {
  CostResiduals r;
  r.samples = samples.size();
  if (samples.empty()) return r;
  double mean = 0;
  for (const CostSample& s : samples) mean += s.ms;
  mean /= double(samples.size());
  double ss_res = 0, ss_tot = 0, ss_rel = 0;
  for (const CostSample& s : samples) {
    const double e = model.predict(s.features) - s.ms;
    ss_res += e * e;
    ss_tot += (s.ms - mean) * (s.ms - mean);
    r.max_abs_ms = std::max(r.max_abs_ms, std::abs(e));
    r.max_relative = std::max(r.max_relative, std::abs(e) / s.ms);
    ss_rel += (e / s.ms) * (e / s.ms);
  }
  r.rms_ms = std::sqrt(ss_res / double(samples.size()));
  r.rms_relative = std::sqrt(ss_rel / double(samples.size()));
  r.r_squared = ss_tot > 0 ? 1.0 - ss_res / ss_tot : (ss_res == 0 ? 1.0 : 0.0);
  return r;
}

CostModel fit_cost_model(const std::vector<CostSample>& samples, CostFitError error) {
  std::map<int, std::vector<const CostSample*>> by_threads;
  for (const CostSample& s : samples) {
    if (!(s.ms > 0) || !std::isfinite(s.ms))
      throw std::invalid_argument("cost model: a measured frame time of " + std::to_string(s.ms) +
                                  " ms (must be positive)");
    by_threads[s.features.threads].push_back(&s);
  }
  if (by_threads.empty()) throw std::invalid_argument("cost model: no samples to fit");
  CostModel model;
  for (const auto& [threads, rows] : by_threads) {
    const Eigen::Index n = static_cast<Eigen::Index>(rows.size()),
                       k = static_cast<Eigen::Index>(kCostTermCount);
    Eigen::MatrixXd a(n, k);
    Eigen::VectorXd b(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto x = cost_terms(rows[static_cast<std::size_t>(i)]->features);
      const double ms = rows[static_cast<std::size_t>(i)]->ms;
      const double w = error == CostFitError::relative ? 1.0 / ms : 1.0;
      for (Eigen::Index j = 0; j < k; ++j) a(i, j) = w * x[static_cast<std::size_t>(j)];
      b(i) = w * ms;
    }
    // Columns to unit norm, so that the rank test compares like with like (a constant of 1 beside
    // millions of pixels); a zero column is undetermined outright.
    Eigen::VectorXd scale(k);
    for (Eigen::Index j = 0; j < k; ++j) {
      const double norm = a.col(j).norm();
      scale(j) = norm > 0 ? norm : 1.0;
      a.col(j) /= scale(j);
    }
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
    qr.setThreshold(kRankThreshold);
    if (qr.rank() < k) {
      std::string undetermined;
      const auto& perm = qr.colsPermutation().indices();
      for (Eigen::Index j = qr.rank(); j < k; ++j)
        undetermined += (undetermined.empty() ? "" : ", ") +
                        std::string(kCostTermNames[static_cast<std::size_t>(perm(j))]);
      throw std::invalid_argument(
          "cost model: the " + std::to_string(n) + " samples at " + std::to_string(threads) +
          " thread(s) determine only " + std::to_string(qr.rank()) + " of the " + std::to_string(k) +
          " terms (vary the features so that these are told apart: " + undetermined + ")");
    }
    const Eigen::VectorXd c = qr.solve(b);
    ThreadCost t;
    t.threads = threads;
    for (Eigen::Index j = 0; j < k; ++j) t.coefficients[static_cast<std::size_t>(j)] = c(j) / scale(j);
    model.by_threads.push_back(t);
  }
  for (ThreadCost& t : model.by_threads) {
    std::vector<CostSample> own;
    for (const CostSample* s : by_threads[t.threads]) own.push_back(*s);
    t.fit = cost_residuals(model, own);
  }
  return model;
}

void write_cost_model(const std::filesystem::path& file, const CostModel& model) {
  nlohmann::json fits = nlohmann::json::array();
  for (const ThreadCost& t : model.by_threads) {
    nlohmann::json c = nlohmann::json::object();
    for (std::size_t i = 0; i < kCostTermCount; ++i) c[std::string(kCostTermNames[i])] = t.coefficients[i];
    fits.push_back({{"threads", t.threads},
                    {"coefficients", c},
                    {"residuals",
                     {{"samples", t.fit.samples},
                      {"rms_ms", t.fit.rms_ms},
                      {"max_abs_ms", t.fit.max_abs_ms},
                      {"rms_relative", t.fit.rms_relative},
                      {"max_relative", t.fit.max_relative},
                      {"r_squared", t.fit.r_squared}}}});
  }
  const nlohmann::json j = {
      {"format", kFormat}, {"version", kVersion}, {"source", model.source}, {"fits", fits}};
  std::ofstream out(file, std::ios::binary);
  out << j.dump(2) << "\n";
  out.close();
  if (!out) throw std::runtime_error(file.string() + ": cannot write the cost model");
}

CostModel read_cost_model(const std::filesystem::path& file) {
  const std::string name = file.string();
  auto fail = [&](const std::string& field, const std::string& what) -> void {
    throw std::runtime_error(name + ": " + (field.empty() ? "" : "field '" + field + "': ") + what);
  };
  if (const std::string why = regular_file_problem(file); !why.empty()) fail("", why);
  std::error_code ec;
  if (std::filesystem::file_size(file, ec) > kMaxFileBytes) fail("", "larger than 1 MiB: not a cost model");
  std::ifstream in(file, std::ios::binary);
  if (!in) fail("", "cannot open the file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    fail("", std::string("not JSON: ") + e.what());
  }
  if (!j.is_object()) fail("", "not a JSON object");
  for (const auto& [key, _] : j.items())
    if (key != "format" && key != "version" && key != "source" && key != "fits")
      fail(key, "unknown (expected format, version, source, fits)");
  if (!j.contains("format") || j["format"] != kFormat)
    fail("format", "must be \"" + std::string(kFormat) + "\"");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() != kVersion)
    fail("version", "must be " + std::to_string(kVersion));
  CostModel m;
  if (j.contains("source")) {
    if (!j["source"].is_string()) fail("source", "must be a string");
    m.source = j["source"].get<std::string>();
  }
  if (!j.contains("fits") || !j["fits"].is_array() || j["fits"].empty())
    fail("fits", "missing, or not a non-empty array");
  const nlohmann::json& fits = j["fits"];
  for (std::size_t i = 0; i < fits.size(); ++i) {
    const std::string at = "fits[" + std::to_string(i) + "]";
    const nlohmann::json& f = fits[i];
    if (!f.is_object()) fail(at, "not an object");
    for (const auto& [key, _] : f.items())
      if (key != "threads" && key != "coefficients" && key != "residuals")
        fail(at + "." + key, "unknown (expected threads, coefficients, residuals)");
    ThreadCost t;
    if (!f.contains("threads") || !f["threads"].is_number_integer() || f["threads"].get<long long>() < 1 ||
        f["threads"].get<long long>() > 1024)
      fail(at + ".threads", "missing, or not an integer in [1, 1024]");
    t.threads = f["threads"].get<int>();
    if (find(m, t.threads)) fail(at + ".threads", std::to_string(t.threads) + " threads appear twice");
    if (!f.contains("coefficients") || !f["coefficients"].is_object()) fail(at + ".coefficients", "missing");
    const nlohmann::json& c = f["coefficients"];
    for (const auto& [key, _] : c.items())
      if (std::find(kCostTermNames.begin(), kCostTermNames.end(), key) == kCostTermNames.end())
        fail(at + ".coefficients." + key, "not a term of the model");
    for (std::size_t k = 0; k < kCostTermCount; ++k) {
      const std::string key(kCostTermNames[k]);
      if (!c.contains(key) || !c[key].is_number() || !std::isfinite(c[key].get<double>()))
        fail(at + ".coefficients." + key, "missing, or not a finite number (ms per unit)");
      t.coefficients[k] = c[key].get<double>();
    }
    if (f.contains("residuals")) {
      const nlohmann::json& r = f["residuals"];
      if (!r.is_object()) fail(at + ".residuals", "not an object");
      auto num = [&](const char* key, double& v) {
        if (!r.contains(key)) return;
        if (!r[key].is_number()) fail(at + ".residuals." + key, "not a number");
        v = r[key].get<double>();
      };
      double samples = 0;
      num("samples", samples);
      t.fit.samples = samples > 0 ? static_cast<std::size_t>(samples) : 0;
      num("rms_ms", t.fit.rms_ms);
      num("max_abs_ms", t.fit.max_abs_ms);
      num("rms_relative", t.fit.rms_relative);
      num("max_relative", t.fit.max_relative);
      num("r_squared", t.fit.r_squared);
    }
    m.by_threads.push_back(t);
  }
  std::sort(m.by_threads.begin(), m.by_threads.end(),
            [](const ThreadCost& a, const ThreadCost& b) { return a.threads < b.threads; });
  return m;
}

}  // namespace mtp::render
