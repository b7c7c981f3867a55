// Nasrabadi 2019 reader: the real files of shared/traces/public (counts, rates and peak speeds from its
// README, the frame formula on every row) and hand-made malformed files.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>

#include "test_support.h"
#include "tracking/traces/trace_error.h"
#include "tracking/traces/trace_nasrabadi.h"
#include "tracking_test_support.h"

using namespace mtp;
using namespace mtp::tracking;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using mtp::tracking::test_support::corpus;

namespace {

struct ReadmeRow {
  const char* file;
  std::size_t rows;
  double peak_deg_s;
};
// shared/traces/public/README.md, table of section 1.
const ReadmeRow kReadme[] = {
    {"0EUCC2/0EUCC2_4.csv", 3595, 245}, {"0EUCC2/0EUCC2_19.csv", 3594, 225},
    {"322SAJ/322SAJ_4.csv", 3595, 250}, {"322SAJ/322SAJ_19.csv", 3594, 172},
    {"FPE9VT/FPE9VT_4.csv", 3595, 328}, {"FPE9VT/FPE9VT_19.csv", 3593, 215},
};

std::string nasrabadi(const std::string& f) {
  return "traces/public/nasrabadi2019/Traces/" + f;
}

std::string error_of(const std::filesystem::path& p, const ValidationPolicy& pol = {}) {
  try {
    read_nasrabadi(p, pol);
  } catch (const TraceError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("Nasrabadi traces read with the README's row counts, rate and peak speed", "[tracking]") {
  const ReadmeRow r = GENERATE(from_range(std::begin(kReadme), std::end(kReadme)));
  const auto path = test::shared_file(nasrabadi(r.file));
  if (!path) return;
  const PoseTrace t = read_nasrabadi(*path);  // the strict default policy: no repair is needed
  CAPTURE(r.file);
  CHECK(t.samples.size() == r.rows);
  CHECK(t.report.repairs() == 0);
  CHECK(t.report.max_norm_error < 1e-4);
  CHECK(t.samples.front().t == TimePoint::origin());
  const double span = (t.samples.back().t - t.samples.front().t).seconds();
  CHECK_THAT(span, WithinAbs(60.1, 0.06));
  CHECK_THAT((t.samples.size() - 1) / span, WithinAbs(59.8, 0.1));
  std::vector<std::int64_t> dt;
  for (std::size_t i = 1; i < t.samples.size(); ++i)
    dt.push_back((t.samples[i].t - t.samples[i - 1].t).count_ns());
  std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
  CHECK(dt[dt.size() / 2] == 17'000'000);
  CHECK(t.report.longest_interval <= Duration::ms(38));
  // The README rounds to whole degrees per second.
  CHECK_THAT(t.report.peak_speed_deg_s, WithinAbs(r.peak_deg_s, 1.0));
}

TEST_CASE("Nasrabadi view vectors match the quaternion by the README's frame formula on every row",
          "[tracking]") {
  const ReadmeRow r = GENERATE(from_range(std::begin(kReadme), std::end(kReadme)));
  const auto path = test::shared_file(nasrabadi(r.file));
  if (!path) return;
  const auto rows = read_nasrabadi_rows(*path);
  REQUIRE(rows.size() == r.rows);
  double worst = 0;
  double swapped_mean = 0, inverse_mean = 0;
  for (const NasrabadiRow& row : rows) {
    worst = std::max(worst, glm::length(nasrabadi_view_vector(row.q) - row.view));
    // Reading w first instead of last, or taking q as world-to-head, gives other rotations: the formula
    // must tell them apart (it can agree by chance on a few rows, where the axes happen to line up).
    const Quat swapped(row.q.x, row.q.y, row.q.z, row.q.w);
    swapped_mean += glm::length(nasrabadi_view_vector(swapped) - row.view) / rows.size();
    inverse_mean += glm::length(nasrabadi_view_vector(glm::conjugate(row.q)) - row.view) / rows.size();
  }
  CAPTURE(r.file);
  CHECK(worst < 1e-4);         // README: max error 3e-5 on the upstream set
  CHECK(swapped_mean > 0.05);  // measured 0.09 to 0.31 on these files
  CHECK(inverse_mean > 0.3);   // measured 0.61 to 1.41
  // In our frame the head looks along −Z: the forward vector of the orientation is R(q)(0,0,−1), and
  // the stored vector is that in the video's frame, turned 180° about +Y.
  const PoseTrace t = read_nasrabadi(*path);
  const Vec3 fwd = t.samples[100].pose.orientation * Vec3(0, 0, -1);
  CHECK_THAT(fwd.x, WithinAbs(-rows[100].view.x, 1e-4));
  CHECK_THAT(fwd.y, WithinAbs(rows[100].view.y, 1e-4));
  CHECK_THAT(fwd.z, WithinAbs(-rows[100].view.z, 1e-4));
}

TEST_CASE("Nasrabadi reader rejects each malformed file with a message naming file and line", "[tracking]") {
  struct Case {
    const char* file;
    const char* line;
    const char* message;
  };
  const Case c = GENERATE(values<Case>({
      {"nasrabadi_header.csv", ":1: ", "is not a number (this format has no header line)"},
      {"nasrabadi_short_row.csv", ":3: ", "expected 8 comma-separated fields"},
      {"nasrabadi_bad_number.csv", ":2: ", "field qz '0.01x4' is not a number"},
      {"nasrabadi_nan.csv", ":3: ", "non-finite value (NaN or infinity)"},
      {"nasrabadi_backwards.csv", ":4: ", "goes backwards"},
      {"nasrabadi_repeat.csv", ":3: ", "repeats that of line 2"},
      {"nasrabadi_not_unit.csv", ":2: ", "quaternion norm 0.5 is not 1"},
      {"nasrabadi_sign_flip.csv", ":3: ", "quaternion sign flip against line 2"},
      {"nasrabadi_gap.csv", ":3: ", "gap of 1000.000000 ms after line 2"},
      {"nasrabadi_jump.csv",
       ":3: ", "implausible jump after line 2: 149.9 deg in 19.300000 ms (limit 2000 deg/s)"},
      {"nasrabadi_w_first.csv", ":1: ", "view vector"},
      {"nasrabadi_empty.csv", ": ", "no data rows"},
  }));
  const std::string msg = error_of(corpus(c.file));
  CAPTURE(msg);
  CHECK_THAT(msg, Contains(std::string(c.file) + c.line));
  CHECK_THAT(msg, Contains(c.message));
}

TEST_CASE("Nasrabadi repairs are the user's choice, counted and located", "[tracking]") {
  ValidationPolicy pol;
  pol.time_repeat = OnProblem::repair;
  const PoseTrace t = read_nasrabadi(corpus("nasrabadi_repeat.csv"), pol);
  CHECK(t.report.rows_read == 4);
  CHECK(t.report.rows_kept == 3);
  CHECK(t.report.dropped_time_repeat == 1);
  REQUIRE(t.report.notes.size() == 1);
  CHECK_THAT(t.report.notes[0], Contains("nasrabadi_repeat.csv:3: dropped"));

  pol = {};
  pol.sign_flip = OnProblem::repair;
  const PoseTrace f = read_nasrabadi(corpus("nasrabadi_sign_flip.csv"), pol);
  CHECK(f.report.sign_flips_fixed == 1);
  CHECK(glm::dot(f.samples[0].pose.orientation, f.samples[1].pose.orientation) > 0);

  pol = {};
  pol.jump = OnProblem::repair;
  const PoseTrace j = read_nasrabadi(corpus("nasrabadi_jump.csv"), pol);
  CHECK(j.report.jumps == 2);  // away and back: a headset taken off and put on again
  CHECK(j.break_before[3] == 1);
  CHECK(j.break_before[2] == 1);
  CHECK(j.report.rows_kept == j.report.rows_read);
}

TEST_CASE("Nasrabadi reader takes CRLF, a BOM, gzip and a file name with spaces", "[tracking]") {
  const PoseTrace plain = read_nasrabadi(corpus("nasrabadi_ok.csv"));
  const PoseTrace odd = read_nasrabadi(corpus("nasrabadi ok crlf bom.csv"));
  const PoseTrace gz = read_nasrabadi(corpus("nasrabadi_ok.csv.gz"));
  REQUIRE(plain.samples.size() == 5);
  REQUIRE(odd.samples.size() == plain.samples.size());
  REQUIRE(gz.samples.size() == plain.samples.size());
  for (std::size_t i = 0; i < plain.samples.size(); ++i) {
    CHECK(odd.samples[i].t == plain.samples[i].t);
    CHECK(gz.samples[i].t == plain.samples[i].t);
    CHECK(angle_between(odd.samples[i].pose.orientation, plain.samples[i].pose.orientation) == 0.0);
    CHECK(angle_between(gz.samples[i].pose.orientation, plain.samples[i].pose.orientation) == 0.0);
  }
  CHECK(plain.samples[1].t == TimePoint::from_ns(23'000'000));
  CHECK(plain.samples[2].t == TimePoint::from_ns(42'300'000));  // "0.0423": variable-width decimals
}
