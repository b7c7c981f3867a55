// predict_bench: ranks the predictors (sim/app/predict_eval.h) on every public trace in
// ../shared/traces/public (or $MTPSIM_SHARED_DIR/traces/public) and on the synthetic motions, printing
// `mtpsim predict`'s table and ranking for each. Gyro-fed predictors get the recording's own gyro where it
// has an IMU (libsurvive i lines, EuRoC imu0), otherwise a gyro simulated by the IMU model from the motion.
// Every predictor (the README's default ten and the added kinds: kExtraPredictors) is timed in the same
// run as constant velocity; the last table gives each one's ns per prediction over every motion and
// horizon (median) beside constant velocity's, and the ratio. Not a test: never part of ctest.
//   predict_bench [HORIZONS_MS,...]   (default 5,10,20,30,50,75,100)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "sim/app/predict_eval.h"
#include "sim/app/predict_output.h"
#include "sim/config/motion_config.h"
#include "tracking/synthetic_motion.h"
#include "tracking/traces/pose_history.h"

namespace fs = std::filesystem;
using mtp::Duration;
using mtp::TimePoint;

namespace {

fs::path public_dir() {
  if (const char* d = std::getenv("MTPSIM_SHARED_DIR")) return fs::path(d) / "traces" / "public";
  return fs::path(MTPSIM_SOURCE_DIR).parent_path() / "shared" / "traces" / "public";
}

// The kinds ranked beside the default ten.
const char* const kExtraPredictors[] = {"adaptive_linear:forgetting=tuned", "mlp",
                                        "imm:cv_accel_noise_deg_s2=tuned"};

// Every row's cost, by predictor, over the run.
std::vector<std::pair<std::string, std::vector<double>>> costs;

void add_costs(const mtp::sim::PredictResult& r) {
  for (const mtp::sim::PredictRow& row : r.rows) {
    if (row.timing != "per_report") continue;
    auto it =
        std::find_if(costs.begin(), costs.end(), [&](const auto& c) { return c.first == row.predictor; });
    if (it == costs.end()) it = costs.insert(costs.end(), {row.predictor, {}});
    it->second.push_back(row.ns_per_prediction);
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

void print_costs() {
  double cv = 0;
  for (const auto& [name, v] : costs)
    if (name == mtp::sim::kRankingBaseline) cv = median(v);
  std::cout
      << "cost (ns per prediction, observe + predict, median over every motion and horizon of this run):\n";
  for (const auto& [name, v] : costs) {
    char line[256];
    std::snprintf(line, sizeof line, "  %-60s %8.1f ns  %5.2f x constant velocity\n", name.c_str(), median(v),
                  cv > 0 ? median(v) / cv : 0.0);
    std::cout << line;
  }
}

void rank(const mtp::sim::PredictMotion& m, const mtp::sim::PredictOptions& o) {
  const mtp::sim::PredictResult r = mtp::sim::evaluate_predictors(m, o);
  add_costs(r);
  std::cout << mtp::sim::predict_table(m, r) << "ranking by RMS:\n"
            << mtp::sim::predict_ranking(r) << "\n"
            << std::flush;
}

// Gyro-fed predictors get the recording's own gyro where it has an IMU (libsurvive, EuRoC), a simulated
// one otherwise.
void rank_trace(const fs::path& file, const std::string& format, const std::vector<std::string>& keys,
                const mtp::sim::PredictOptions& o) {
  std::shared_ptr<const mtp::tracking::RecordedImu> imu;
  const auto truth = mtp::sim::load_trace(file, format, keys, "predict_bench", nullptr, &imu);
  rank(mtp::sim::trace_motion(*truth, fs::relative(file, public_dir()).string() + " (" + format + ")",
                              imu.get(), true),
       o);
}

void rank_synthetic(const mtp::tracking::MotionSource& truth, const mtp::sim::PredictOptions& o) {
  const Duration span = Duration::s(30), period = Duration::ns(16'666'667);  // 60 Hz reports, as the traces
  std::vector<TimePoint> times;
  for (TimePoint t = TimePoint::origin(); t <= TimePoint::origin() + span; t += period) times.push_back(t);
  mtp::sim::PredictMotion m;
  m.name = truth.describe() + " (synthetic, 60 Hz reports)";
  m.truth = &truth;
  m.reports = mtp::sim::reports_at(truth, times);
  m.begin = times.front();
  m.end = times.back();
  m.gyro_source = mtp::sim::add_simulated_gyro(m.reports, truth, m.begin, m.end, {}, 1);
  rank(m, o);
}

}  // namespace

int main(int argc, char** argv) {
  mtp::sim::PredictOptions o;
  for (const char* p : kExtraPredictors) o.predictors.push_back(p);
  if (argc > 1) {
    o.horizons_ms.clear();
    std::stringstream s(argv[1]);
    std::string h;
    while (std::getline(s, h, ',')) o.horizons_ms.push_back(std::atof(h.c_str()));
  }
  int failures = 0;
  const fs::path pub = public_dir();
  if (!fs::is_directory(pub)) {
    std::cout << "public traces: not found at " << pub.string()
              << " (set MTPSIM_SHARED_DIR); synthetic only\n\n";
  } else {
    // The formats the public README lists: Nasrabadi CSV, libsurvive .rec.gz (POSE lines), and a usbmon
    // pcap of a Vive's IMU, which holds no poses (and a stationary headset): nothing to rank there.
    struct Trace {
      fs::path file;
      std::string format;
      std::vector<std::string> keys;  // further [motion] keys
      bool operator<(const Trace& o) const { return file < o.file; }
    };
    std::vector<Trace> traces;
    for (const auto& e : fs::recursive_directory_iterator(pub / "nasrabadi2019"))
      if (e.is_regular_file() && e.path().extension() == ".csv")
        traces.push_back({e.path(), "nasrabadi", {}});
    std::sort(traces.begin(), traces.end());
    // The Index recording repeats a few POSE timestamps: the first of each is kept, as the README's
    // example trace configs do.
    traces.push_back({pub / "libsurvive-extras-data" / "tests" / "index-yank-up-down.rec.gz",
                      "libsurvive",
                      {"on_time_repeat = \"drop\""}});
    for (const Trace& t : traces) {
      try {
        std::cout << "== " << t.file.string() << " --format " << t.format;
        for (const std::string& k : t.keys) std::cout << " --set '" << k << "'";
        std::cout << "\n";
        rank_trace(t.file, t.format, t.keys, o);
      } catch (const std::exception& e) {
        std::cout << t.file.string() << ": error: " << e.what() << "\n\n";
        ++failures;
      }
    }
    std::cout
        << "libsurvive-extras-data/tests/vive_cal.pcap.gz: not ranked: a USB capture of a stationary HMD's "
           "IMU (no poses, no motion)\n\n";
  }
  mtp::tracking::ConstantTurn turn(120.0);
  mtp::tracking::Sinusoid sine(20.0, 0.5);
  mtp::tracking::MinJerkTurns minjerk(mtp::tracking::MinJerkConfig{});
  const auto band = mtp::tracking::band_limited_motion({});
  const auto tremor = mtp::tracking::standing_tremor({});
  for (const mtp::tracking::MotionSource* m :
       std::initializer_list<const mtp::tracking::MotionSource*>{&turn, &sine, &minjerk, &band, &tremor})
    rank_synthetic(*m, o);
  print_costs();
  return failures ? 1 : 0;
}
