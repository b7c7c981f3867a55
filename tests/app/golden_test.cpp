// Golden summaries (tests/golden/): every example experiment (experiments/*.toml) and every `mtpsim
// predict` result the README quotes is run here through the CLI and compared with its golden, and every
// number README.md and the examples' comments quote is compared with the golden field it names
// (tests/golden/quotes.json). A change that moves a number fails here until scripts/update-goldens.sh
// rewrites the goldens and the quotes (MTPSIM_UPDATE_GOLDENS=1 runs these tests as the writer); the
// diff shows both.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sim/app/predict_eval.h"
#include "sim/config/motion_config.h"
#include "test_support.h"

namespace {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using mtp::test::quoted;

// Runs are deterministic: the same config and seed give byte-identical results on one build. Between
// platforms only floating point may differ: libm's sin, cos, tan, log and pow are not correctly
// rounded (glibc versions differ in the last ulp) and Highway picks the SIMD target at run time (FMA
// or not): last-ulp differences, which a run's sums and means carry far below 1e-9 relative (a few
// thousand terms of ~1e-16 each). 1e-9 relative leaves room for that and catches any change of the model.
// Counts and names compare exactly. (A quantile sits in a histogram bucket: a value exactly on a boundary
// could change bucket; none has so far.)
constexpr double kGoldenRelTolerance = 1e-9;

bool updating() {
  const char* v = std::getenv("MTPSIM_UPDATE_GOLDENS");
  return v && *v && std::string(v) != "0";
}
fs::path golden_dir() {
  return mtp::test::source_dir() / "tests" / "golden";
}
fs::path golden_path(const std::string& name) {
  return golden_dir() / (name + ".json");
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error(p.string() + ": cannot open");
  return json::parse(in);
}
void write_json(const fs::path& p, const json& j) {
  mtp::test::write_text(p, j.dump(2) + "\n");
}

// The quotes manifest: what README.md and experiments/*.toml quote, and from which golden field.
json quotes_manifest() {
  return read_json(golden_dir() / "quotes.json");
}

// A quote's field "GOLDEN/POINTER", e.g. "quickstart/error_px/mean": the golden's name and the JSON
// pointer into its values.
std::pair<std::string, std::string> split_field(const std::string& f) {
  const std::size_t slash = f.find('/');
  if (slash == std::string::npos)
    throw std::runtime_error("quotes.json: field '" + f + "' is not GOLDEN/POINTER");
  return {f.substr(0, slash), f.substr(slash)};
}

// The fields a golden keeps: `base`, and every field a quote takes from it.
std::vector<std::string> with_quoted_fields(const std::string& golden, std::vector<std::string> base) {
  const json manifest = quotes_manifest();  // held: a range-for over a temporary's member would dangle
  for (const json& q : manifest.at("quotes"))
    for (const json& f : q["fields"])
      if (split_field(f).first == golden) base.push_back(split_field(f).second);
  std::sort(base.begin(), base.end());
  base.erase(std::unique(base.begin(), base.end()), base.end());
  return base;
}

// Compares `fresh` (the run's document) with the golden `name` on every field the golden holds; in
// update mode writes the golden from `fields` of `fresh` instead.
void compare_or_write(const std::string& name, const std::string& command, const json& fresh,
                      const std::vector<std::string>& fields) {
  if (updating()) {
    json values = json::object();
    for (const std::string& f : with_quoted_fields(name, fields)) {
      const json::json_pointer p(f);
      values[f] = fresh.contains(p) ? fresh.at(p) : json();
    }
    write_json(golden_path(name), {{"command", command}, {"values", values}});
    return;
  }
  INFO("golden " << golden_path(name).string() << " (regenerate: scripts/update-goldens.sh)");
  REQUIRE(fs::exists(golden_path(name)));
  const json golden = read_json(golden_path(name));
  CHECK(golden["command"] == command);
  for (const std::string& f : with_quoted_fields(name, {})) CHECK(golden["values"].contains(f));
  for (const auto& [f, want] : golden["values"].items()) {
    const json::json_pointer p(f);
    INFO(name << " " << f);
    REQUIRE(fresh.contains(p));
    const json& got = fresh.at(p);
    if (want.is_number_float() || got.is_number_float()) {
      REQUIRE(got.is_number());
      CHECK_THAT(got.get<double>(), Catch::Matchers::WithinRel(want.get<double>(), kGoldenRelTolerance) ||
                                        Catch::Matchers::WithinAbs(want.get<double>(), 1e-300));
    } else {
      CHECK(got == want);
    }
  }
}

// The statistics of a run that a golden keeps: the headline distributions, the latency spans'
// means, presentation counts, and the first, middle and last measured lines.
std::vector<std::string> run_fields(const json& summary) {
  std::vector<std::string> f = {"/measured_refreshes", "/events", "/prediction_horizon_ms/mean"};
  for (const char* d : {"/error_px", "/error_px_max", "/error_angle_px", "/latency_ms"})
    for (const char* s : {"/count", "/mean", "/min", "/p50", "/p95", "/p99", "/max"})
      f.push_back(std::string(d) + s);
  for (const char* s : {"tracking", "staleness", "app", "wait", "display"})
    f.push_back(std::string("/latency_spans_ms/") + s + "/mean");
  for (const char* s :
       {"refreshes", "repeated_refreshes", "torn_refreshes", "tear_lines", "frames_shown", "frames_dropped"})
    f.push_back(std::string("/presentation/") + s);
  const std::size_t n = summary.contains("rows") ? summary["rows"].size() : 0;
  if (n > 0)
    for (std::size_t i : {std::size_t{0}, n / 2, n - 1})
      for (const char* s : {"/line", "/error_px/mean", "/latency_ms/mean", "/error_px/max"})
        f.push_back("/rows/" + std::to_string(i) + s);
  return f;
}

std::string file_text(const fs::path& p) {
  return mtp::test::read_text(p);
}

bool needs_shared(const fs::path& toml) {
  return file_text(toml).find("shared/traces/public") != std::string::npos;
}

std::vector<fs::path> examples() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(mtp::test::source_dir() / "experiments"))
    if (e.path().extension() == ".toml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// predict.csv as {predictor: {horizon_ms: {timing: {column: value}}}} (the wall-clock cost is in
// predict_timing.csv).
json predict_document(const fs::path& csv) {
  std::istringstream in(file_text(csv));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream h(line); std::getline(h, line, ',');) header.push_back(line);
  json doc = json::object();
  while (std::getline(in, line)) {
    std::vector<std::string> cell;
    std::stringstream r(line);
    for (std::string c; std::getline(r, c, ',');) cell.push_back(c);
    cell.resize(header.size());
    json& row = doc[cell[0]][cell[1]][cell[2]];
    for (std::size_t k = 3; k < header.size(); ++k)
      row[header[k]] = cell[k].empty() ? json() : json(std::stod(cell[k]));
  }
  return doc;
}

// The `mtpsim predict` runs the README quotes: the six public Nasrabadi files, at the horizons quoted.
const char* const kPredictFiles[] = {"0EUCC2/0EUCC2_4",  "0EUCC2/0EUCC2_19", "322SAJ/322SAJ_4",
                                     "322SAJ/322SAJ_19", "FPE9VT/FPE9VT_4",  "FPE9VT/FPE9VT_19"};
const char* const kPredictHorizons = "20,50";
// The pooled run over the six: the default ten and the kinds added since, each file half split.
const char* const kPooledPredictors =
    "none,constant_velocity:rate=reports,constant_acceleration:rate=reports,"
    "constant_velocity:rate=reports:adaptive_speed_deg_s=tuned,double_exponential:alpha=tuned,"
    "alpha_beta_gamma:theta=tuned,kalman:use_gyro=false:accel_noise_deg_s2=tuned,"
    "kalman:accel_noise_deg_s2=tuned,constant_velocity:rate=gyro,constant_acceleration:rate=gyro,"
    "adaptive_linear:forgetting=tuned,mlp";
const char* const kPooledWhat =
    "each tuned on its first half, one value per horizon over the six, and scored on its second half; "
    "the gyro-fed predictors' gyro simulated";

std::string stem_of(const std::string& file) {
  return file.substr(file.find('/') + 1);
}

std::vector<std::string> predict_fields(const json& doc) {
  std::vector<std::string> f;
  for (const auto& [pred, hs] : doc.items())
    for (const auto& [h, ts] : hs.items())
      for (const auto& [t, cols] : ts.items())
        for (const char* c : {"rms_deg", "p95_deg", "max_deg", "jitter_deg"})
          if (cols.contains(c)) f.push_back("/" + pred + "/" + h + "/" + t + "/" + c);
  return f;
}

// A number with a result's unit (ms, px, degrees, percent) as the README and the comments write it:
// "13.8 ms", "0.300°", "62 px"; not "15 px/deg" or "2 msaa".
const std::regex kQuantity(R"((\d+(?:\.\d+)?) ?(ms|px|°|%)(?![A-Za-z/]))");

struct Token {
  std::size_t pos, len;
  std::string number;
};
std::vector<Token> tokens(const std::string& text) {
  std::vector<Token> out;
  for (std::sregex_iterator it(text.begin(), text.end(), kQuantity), end; it != end; ++it) {
    const auto p = static_cast<std::size_t>(it->position(0));
    if (p > 0 && (std::isalnum(static_cast<unsigned char>(text[p - 1])) || text[p - 1] == '.')) continue;
    out.push_back({p, static_cast<std::size_t>(it->length(0)), (*it)[1].str()});
  }
  return out;
}

// `value` written with the decimals of `as_written`.
std::string formatted(double value, const std::string& as_written) {
  const auto dot = as_written.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(as_written.size() - dot - 1);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

double golden_value(const std::string& golden_field) {
  const auto [golden, field] = split_field(golden_field);
  const json g = read_json(golden_path(golden));
  if (!g["values"].contains(field) || !g["values"][field].is_number())
    throw std::runtime_error(golden + ".json has no number at '" + field + "'");
  return g["values"][field].get<double>();
}

// The quote's text with each quantity rewritten from its golden field.
std::string requoted(const json& q) {
  std::string text = q["text"].get<std::string>();
  const std::vector<Token> ts = tokens(text);
  if (ts.size() != q["fields"].size())
    throw std::runtime_error("quote '" + text + "' has " + std::to_string(ts.size()) + " quantities and " +
                             std::to_string(q["fields"].size()) + " fields");
  for (std::size_t k = ts.size(); k-- > 0;) {
    const std::string v = formatted(golden_value(q["fields"][k]), ts[k].number);
    text.replace(ts[k].pos, ts[k].number.size(), v);
  }
  return text;
}

std::size_t count_of(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t p = text.find(part); p != std::string::npos; p = text.find(part, p + 1)) ++n;
  return n;
}

// The parts of a file whose quantities must be linked: a TOML's comments; the README outside code
// blocks, the generated tables and HTML comments. Everything else blanked (offsets kept).
std::string checked_part(const fs::path& file) {
  std::string t = file_text(file);
  std::string out(t.size(), ' ');
  const bool toml = file.extension() == ".toml";
  bool code = false, generated = false;
  for (std::size_t b = 0; b < t.size();) {
    std::size_t e = t.find('\n', b);
    if (e == std::string::npos) e = t.size();
    const std::string line = t.substr(b, e - b);
    if (!toml && line.rfind("```", 0) == 0) code = !code;
    if (!toml && line.find(":begin") != std::string::npos && line.rfind("<!--", 0) == 0) generated = true;
    if (!toml && line.find(":end") != std::string::npos && line.rfind("<!--", 0) == 0) generated = false;
    const std::size_t from = toml ? line.find('#') : 0;
    if (!code && !generated && from != std::string::npos)
      std::copy(t.begin() + b + from, t.begin() + e, out.begin() + b + from);
    b = e + 1;
  }
  for (std::size_t p = out.find("<!--"); p != std::string::npos; p = out.find("<!--", p)) {
    const std::size_t e = std::min(out.find("-->", p), out.size());
    std::fill(out.begin() + p, out.begin() + e, ' ');
  }
  return out;
}

// The numbers a TOML sets (its inputs): a comment saying "8 ms" of `render_time_ms = 8.0` quotes input.
std::set<double> config_values(const fs::path& toml) {
  std::set<double> v;
  std::istringstream in(file_text(toml));
  const std::regex assign(R"(^\s*\w+\s*=\s*(-?\d+(?:\.\d+)?)\s*$)");
  std::smatch m;
  for (std::string line; std::getline(in, line);)
    if (std::regex_match(line, m, assign)) v.insert(std::stod(m[1].str()));
  return v;
}

std::vector<fs::path> quoting_files() {
  std::vector<fs::path> f = examples();
  f.insert(f.begin(), mtp::test::source_dir() / "README.md");
  return f;
}

std::string in_repo(const fs::path& p) {
  return fs::relative(p, mtp::test::source_dir()).generic_string();
}

// README's generated block of predict results: the table of the RMS error per file at each quoted
// horizon, per report, from the predict goldens.
std::string predict_block() {
  const char* cols[] = {"none", "constant_velocity:rate=reports", "double_exponential:alpha=tuned",
                        "alpha_beta_gamma:theta=tuned", "kalman:use_gyro=false:accel_noise_deg_s2=tuned"};
  std::ostringstream o;
  o << "| file | horizon | none | constant velocity | DESP | ABG | Kalman | first (of every predictor) |\n";
  o << "|---|---|---|---|---|---|---|---|\n";
  std::map<std::string, std::map<std::string, int>> firsts;  // horizon: predictor: files it ranks first on
  for (const char* file : kPredictFiles) {
    const json g = read_json(golden_path("predict-" + stem_of(file)))["values"];
    for (const char* h : {"20", "50"}) {
      o << "| " << stem_of(file) << " | " << h << " ms |";
      const auto rms = [&](const std::string& p) {
        const std::string f = "/" + p + "/" + h + "/per_report/rms_deg";
        return g.contains(f) ? g[f].get<double>() : NAN;
      };
      for (const char* c : cols) o << " " << formatted(rms(c), "0.000") << "° |";
      std::string best;
      double best_rms = INFINITY;
      for (const auto& [f, v] : g.items())
        if (f.find("/" + std::string(h) + "/per_report/rms_deg") != std::string::npos &&
            v.get<double>() < best_rms)
          best_rms = v.get<double>(), best = f.substr(1, f.find('/', 1) - 1);
      o << " " << best << " " << formatted(best_rms, "0.000") << "° |\n";
      ++firsts[h][best];
    }
  }
  o << "\nRanking first, of the " << std::size(kPredictFiles) << " files:";
  for (const auto& [h, by] : firsts) {
    o << (h == firsts.begin()->first ? " at " : "; at ") << h << " ms";
    const char* sep = " ";
    for (const auto& [p, n] : by) o << sep << p << " on " << n, sep = ", ";
  }
  o << ".\n";
  o << "\nPooled over the " << std::size(kPredictFiles) << " files (" << kPooledWhat
    << "), first by RMS, and its gain over constant velocity with the 95% bootstrap interval over files:\n\n";
  o << "| timing | horizon | constant velocity | first | its RMS | gain | interval "
       "|\n|---|---|---|---|---|---|---|\n";
  const json g = read_json(golden_path("predict-pooled-public"))["values"];
  for (const char* t : {"per_report", "display"})
    for (const char* h : {"20", "50"}) {
      std::string best;
      double best_rms = INFINITY;
      const std::string tail = "/" + std::string(h) + "/" + t + "/rms_deg";
      for (const auto& [f, v] : g.items())
        if (f.size() > tail.size() && f.compare(f.size() - tail.size(), tail.size(), tail) == 0 &&
            v.get<double>() < best_rms)
          best_rms = v.get<double>(), best = f.substr(1, f.size() - tail.size() - 1);
      const auto at = [&](const std::string& p, const char* c) {
        return g["/" + p + "/" + h + "/" + t + "/" + c].get<double>();
      };
      o << "| " << t << " | " << h << " ms | "
        << formatted(at("constant_velocity:rate=reports", "rms_deg"), "0.000") << "° | " << best << " | "
        << formatted(best_rms, "0.000") << "° | " << formatted(100 * at(best, "gain_vs_cv"), "0.0") << "% | ["
        << formatted(100 * at(best, "gain_ci_low"), "0.0") << "%, "
        << formatted(100 * at(best, "gain_ci_high"), "0.0") << "%] |\n";
    }
  return o.str();
}

// Runs of an example with one edit, whose results the README or the example's comment quotes beside
// the example's own: the edit replaces `from` (which must occur once) by `to`.
struct Variant {
  const char* example;
  const char* name;  // the golden's
  const char* from;
  const char* to;
  const char* says;  // how the golden's command describes it
};
const Variant kVariants[] = {
    {"positional_warp", "positional_warp-orientation", "warp = \"positional\"\n", "warp = \"orientation\"\n",
     "with [compositor] warp = \"orientation\""},
    {"tweening", "tweening-warp_none", "warp = \"orientation\"\n", "warp = \"none\"\n",
     "with [compositor] warp = \"none\""},
    // README: the headline against the worst point with 8 points across the reference line.
    {"quickstart", "quickstart-columns8", "lines = 32\n", "lines = 32\ncolumns = 8\n",
     "with [metrics] columns = 8"},
    // What the example's comment tells the user to do to see it without prediction.
    {"prediction", "prediction-none", "kind = \"constant_velocity\"\nrate = \"gyro\"\n", "kind = \"none\"\n",
     "with [predictor] kind = \"none\" and its rate line removed"},
};

// The variant's config, written to `dir`: the example's text edited, its shared paths made absolute.
fs::path write_variant(const Variant& v, const fs::path& dir) {
  std::string text = file_text(mtp::test::source_dir() / "experiments" / (std::string(v.example) + ".toml"));
  if (count_of(text, v.from) != 1)
    throw std::runtime_error(std::string(v.example) + ".toml: '" + v.from + "' not once");
  text.replace(text.find(v.from), std::string(v.from).size(), v.to);
  if (const auto shared = mtp::test::shared_dir())
    for (std::size_t p; (p = text.find("\"../../shared/")) != std::string::npos;)
      text.replace(p + 1, 13, shared->generic_string() + "/");
  const fs::path out = dir / (std::string(v.name) + ".toml");
  mtp::test::write_text(out, text);
  return out;
}

const char* const kPredictBegin =
    "<!-- predict:begin (generated from tests/golden/predict-*.json by scripts/update-goldens.sh, do not "
    "edit) "
    "-->\n";
const char* const kPredictEnd = "<!-- predict:end -->\n";

}  // namespace

TEST_CASE("Every example experiment reproduces its golden summary", "[cli][golden]") {
  const std::vector<fs::path> ex = examples();
  REQUIRE(ex.size() >= 8);
  mtp::test::ScratchDir dir("golden_examples");
  for (const fs::path& toml : ex) {
    // Examples that replay shared recordings need ../shared beside the checkout.
    if (needs_shared(toml) && !mtp::test::shared_file("traces/public/README.md")) continue;
    const fs::path out = dir.path() / toml.stem();
    const mtp::test::CliRun r = mtp::test::run_mtpsim("run -q " + quoted(toml) + " -o " + quoted(out));
    INFO(toml.filename().string() << ": " << r.output);
    REQUIRE(r.exit_code == 0);
    const json summary = read_json(out / "summary.json");
    compare_or_write(toml.stem().string(), "mtpsim run " + in_repo(toml), summary, run_fields(summary));
  }
  for (const Variant& v : kVariants) {
    const fs::path toml = mtp::test::source_dir() / "experiments" / (std::string(v.example) + ".toml");
    if (needs_shared(toml) && !mtp::test::shared_file("traces/public/README.md")) continue;
    const fs::path out = dir.path() / v.name;
    const mtp::test::CliRun r =
        mtp::test::run_mtpsim("run -q " + quoted(write_variant(v, dir.path())) + " -o " + quoted(out));
    INFO(v.name << ": " << r.output);
    REQUIRE(r.exit_code == 0);
    const json summary = read_json(out / "summary.json");
    compare_or_write(v.name, "mtpsim run " + in_repo(toml) + " " + v.says, summary, run_fields(summary));
  }
  // The prediction-none variant is what the example's comment tells the user to do (kind = "none"
  // alone is refused: rate applies only to the extrapolating kinds).
  CHECK_THAT(file_text(mtp::test::source_dir() / "experiments" / "prediction.toml"),
             Catch::Matchers::Contains("set [predictor] kind = \"none\" and delete the rate line"));
}

TEST_CASE("Every mtpsim predict result the README quotes reproduces its golden", "[cli][golden]") {
  mtp::test::ScratchDir dir("golden_predict");
  for (const char* file : kPredictFiles) {
    const std::string rel = std::string("traces/public/nasrabadi2019/Traces/") + file + ".csv";
    const auto trace = mtp::test::shared_file(rel);
    if (!trace) return;
    const fs::path out = dir.path() / stem_of(file);
    const std::string args = "--format nasrabadi --horizons " + std::string(kPredictHorizons);
    const mtp::test::CliRun r =
        mtp::test::run_mtpsim("predict " + quoted(*trace) + " " + args + " -o " + quoted(out));
    INFO(file << ": " << r.output);
    REQUIRE(r.exit_code == 0);
    const json doc = predict_document(out / "predict.csv");
    compare_or_write("predict-" + stem_of(file), "mtpsim predict ../shared/" + rel + " " + args, doc,
                     predict_fields(doc));
  }
}

TEST_CASE("Pooled over the six public Nasrabadi files, every predictor's RMS and gain reproduce their golden",
          "[cli][golden]") {
  std::string files;
  for (const char* file : kPredictFiles) {
    const std::string rel = std::string("traces/public/nasrabadi2019/Traces/") + file + ".csv";
    const auto trace = mtp::test::shared_file(rel);
    if (!trace) return;
    files += quoted(*trace) + " ";
  }
  mtp::test::ScratchDir dir("golden_predict_pooled");
  const std::string args =
      std::string("--format nasrabadi --horizons ") + kPredictHorizons + " --predictors " + kPooledPredictors;
  const mtp::test::CliRun r =
      mtp::test::run_mtpsim("predict " + files + args + " -o " + quoted(dir.path() / "out"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const json doc = predict_document(dir.path() / "out" / "predict_pooled.csv");
  std::vector<std::string> fields;
  for (const auto& [pred, hs] : doc.items())
    for (const auto& [h, ts] : hs.items())
      for (const auto& [t, cols] : ts.items())
        for (const char* c : {"rms_deg", "hf_jitter_deg", "gain_vs_cv", "gain_ci_low", "gain_ci_high"})
          if (cols.contains(c) && !cols[c].is_null())
            fields.push_back("/" + pred + "/" + h + "/" + t + "/" + c);
  compare_or_write("predict-pooled-public", "mtpsim predict (the six public Nasrabadi files) " + args, doc,
                   fields);
}

TEST_CASE("Pooled over the six public Nasrabadi recordings, the 50 ms errors reproduce their golden",
          "[app][golden]") {
  // Whole recordings, nothing tuned, per report (as tests/app/predict_eval_test.cpp's reference):
  // the RMS over every prediction of the six files together.
  std::map<std::string, std::pair<double, double>> sum;  // predictor: (Σ n·rms², Σ n)
  for (const char* file : kPredictFiles) {
    const auto path =
        mtp::test::shared_file(std::string("traces/public/nasrabadi2019/Traces/") + file + ".csv");
    if (!path) return;
    const auto truth = mtp::sim::load_trace(*path, "nasrabadi", {}, "test");
    const mtp::sim::PredictMotion m = mtp::sim::trace_motion(*truth, file, nullptr, false);
    mtp::sim::PredictOptions o;
    o.predictors = {"none", "constant_velocity:rate=reports"};
    o.horizons_ms = {50};
    o.hold_out = false;
    const mtp::sim::PredictResult r = mtp::sim::evaluate_predictors(m, o);
    for (const std::string& p : o.predictors) {
      const auto* row = mtp::sim::find_row(r, p, 50, "per_report");
      REQUIRE(row);
      const auto n = static_cast<double>(row->predictions);
      sum[p].first += n * row->rms_deg * row->rms_deg;
      sum[p].second += n;
    }
  }
  json doc;
  for (const auto& [p, s] : sum) doc[p]["50"]["per_report"]["rms_deg"] = std::sqrt(s.first / s.second);
  compare_or_write("predict-pooled-nasrabadi", "whole recordings, per report (tests/app/golden_test.cpp)",
                   doc, predict_fields(doc));
}

TEST_CASE("Every number README.md and the examples quote equals its golden field at the quoted precision",
          "[app][golden]") {
  json manifest = quotes_manifest();
  std::map<std::string, std::string> rewritten;  // file: its text with the quotes rewritten (update mode)
  for (json& q : manifest["quotes"]) {
    const std::string file = q["file"];
    if (!rewritten.count(file)) rewritten[file] = file_text(mtp::test::source_dir() / file);
    std::string& text = rewritten[file];
    const std::string quote = q["text"];
    INFO(file << ": \"" << quote << "\" from " << q["fields"].dump());
    REQUIRE(count_of(text, quote) == 1);  // one place, so the quote is unambiguous
    const auto missing = std::find_if(q["fields"].begin(), q["fields"].end(), [](const json& f) {
      return !fs::exists(golden_path(split_field(f).first));
    });
    if (missing != q["fields"].end()) {
      WARN("skipped: no golden for " << missing->get<std::string>() << " (its run needs ../shared)");
      continue;
    }
    const std::string want = requoted(q);
    if (updating()) {
      text.replace(text.find(quote), quote.size(), want);
      q["text"] = want;
    } else {
      CHECK(quote == want);
    }
  }
  if (updating()) {
    for (const auto& [file, text] : rewritten) mtp::test::write_text(mtp::test::source_dir() / file, text);
    write_json(golden_dir() / "quotes.json", manifest);
  }
}

TEST_CASE(
    "Every quantity in README.md and the examples' comments is linked to a golden or said not to be a result",
    "[app][golden]") {
  const json manifest = quotes_manifest();
  for (const fs::path& file : quoting_files()) {
    const std::string rel = in_repo(file);
    const std::string part = checked_part(file);
    const std::string text = file_text(file);
    std::vector<std::pair<std::size_t, std::size_t>> linked;  // spans of the quotes in this file
    for (const json& q : manifest.at("quotes"))
      if (q["file"] == rel && text.find(q["text"].get<std::string>()) != std::string::npos)
        linked.emplace_back(text.find(q["text"].get<std::string>()), q["text"].get<std::string>().size());
    std::set<std::string> not_results;
    if (manifest["not_results"].contains(rel))
      for (const json& t : manifest["not_results"][rel]["quantities"])
        not_results.insert(t.get<std::string>());
    const std::set<double> inputs = file.extension() == ".toml" ? config_values(file) : std::set<double>{};
    for (const Token& t : tokens(part)) {
      const std::string q = part.substr(t.pos, t.len);
      const bool in_quote = std::any_of(linked.begin(), linked.end(), [&](const auto& s) {
        return t.pos >= s.first && t.pos + t.len <= s.first + s.second;
      });
      INFO(rel << ": '" << q << "' at offset " << t.pos
               << " is neither in a quote of tests/golden/quotes.json nor listed under not_results");
      CHECK((in_quote || not_results.count(q) || inputs.count(std::stod(t.number))));
    }
  }
}

TEST_CASE("The README's table of predict results is the one its goldens give", "[app][golden]") {
  for (const char* file : kPredictFiles)
    if (!fs::exists(golden_path("predict-" + stem_of(file)))) return;
  const fs::path readme = mtp::test::source_dir() / "README.md";
  std::string text = file_text(readme);
  const std::size_t b = text.find(kPredictBegin), e = text.find(kPredictEnd);
  REQUIRE(b != std::string::npos);
  REQUIRE(e != std::string::npos);
  const std::size_t from = b + std::string(kPredictBegin).size();
  if (updating()) {
    text.replace(from, e - from, predict_block());
    mtp::test::write_text(readme, text);
  } else {
    CHECK(text.substr(from, e - from) == predict_block());
  }
}
