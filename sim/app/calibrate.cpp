#include "sim/app/calibrate.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sim/core/input_file.h"

namespace mtp::sim {

namespace {
std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    out.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

bool number_of(const std::string& s, double& v) {
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, v);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(v);
}

// The header's index of each wanted column, or an error naming the file, line 1 and the missing ones.
std::vector<std::size_t> column_indices(const std::filesystem::path& file,
                                        const std::vector<std::string>& header,
                                        const std::vector<std::string>& wanted) {
  std::vector<std::size_t> at;
  std::string missing;
  for (const std::string& w : wanted) {
    const auto it = std::find(header.begin(), header.end(), w);
    if (it == header.end())
      missing += (missing.empty() ? "'" : ", '") + w + "'";
    else
      at.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  if (!missing.empty()) {
    std::string have;
    for (const std::string& h : header) have += (have.empty() ? "" : ", ") + h;
    throw std::runtime_error(file.string() + ":1: no column " + missing + " (the header has: " + have +
                             "); name the log's columns with --imu-column, --predict-column, --render-column "
                             "and --time-column");
  }
  return at;
}
}  // namespace

RuntimeLog read_runtime_log(const std::filesystem::path& file, const LogColumns& columns) {
  if (const std::string why = regular_file_problem(file); !why.empty())
    throw std::runtime_error(file.string() + ": the log " + why);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open the log");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(file.string() + ":1: the log is empty (no header)");
  const std::vector<std::string> header = cells_of(line);
  const std::vector<std::string> wanted = {columns.spans[0], columns.spans[1], columns.spans[2],
                                           columns.wall_time};
  const std::vector<std::size_t> at = column_indices(file, header, wanted);
  RuntimeLog log;
  log.file = file;
  double last_time = -INFINITY;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = cells_of(line);
    double v[4];
    for (std::size_t k = 0; k < 4; ++k) {
      const std::string where =
          file.string() + ":" + std::to_string(line_no) + ": column '" + wanted[k] + "'";
      if (at[k] >= cells.size())
        throw std::runtime_error(where + ": the row has only " + std::to_string(cells.size()) + " fields");
      if (!number_of(cells[at[k]], v[k]))
        throw std::runtime_error(where + ": '" + cells[at[k]] + "' is not a finite number");
    }
    if (v[3] < last_time)
      throw std::runtime_error(file.string() + ":" + std::to_string(line_no) + ": column '" + wanted[3] +
                               "': " + cells[at[3]] + " goes back from the previous row's; " + wanted[3] +
                               " must not decrease");
    last_time = v[3];
    for (std::size_t k = 0; k < 3; ++k) log.spans[k].push_back(v[k]);
  }
  if (log.spans[0].size() < kMinLogRows)
    throw std::runtime_error(file.string() + ": " + std::to_string(log.spans[0].size()) +
                             " rows; calibrating needs at least " + std::to_string(kMinLogRows));
  return log;
}

std::vector<double> distance_levels() {
  std::vector<double> q;
  for (int k = 1; k <= 19; ++k) q.push_back(0.05 * k);
  return q;
}

double quantile_of(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1) * q;
  const auto i = static_cast<std::size_t>(std::floor(h));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (h - static_cast<double>(i)) * (v[j] - v[i]);
}

double quantile_distance(const std::array<std::vector<double>, 3>& a,
                         const std::array<std::vector<double>, 3>& b) {
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    std::vector<double> sa = a[k], sb = b[k];
    std::sort(sa.begin(), sa.end());
    std::sort(sb.begin(), sb.end());
    for (double q : distance_levels()) {
      const double d = quantile_of(sa, q) - quantile_of(sb, q);
      sum += d * d;
      ++n;
    }
  }
  return std::sqrt(sum / n);
}

FitKey parse_fit_key(const std::string& spec) {
  const std::size_t eq = spec.find('='), colon = spec.rfind(':');
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("--fit '" + spec + "': " + why +
                                 " (write KEY=LO:HI, e.g. app.render_time_ms=1:10)");
  };
  if (eq == std::string::npos || eq == 0) throw bad("no key before '='");
  if (colon == std::string::npos || colon < eq) throw bad("no range LO:HI after '='");
  FitKey k;
  k.key = spec.substr(0, eq);
  if (!number_of(spec.substr(eq + 1, colon - eq - 1), k.lo) || !number_of(spec.substr(colon + 1), k.hi))
    throw bad("the range's ends are not numbers");
  if (!(k.lo < k.hi)) throw bad("LO must be below HI");
  return k;
}

FitResult coordinate_search(const std::vector<FitKey>& keys,
                            const std::function<double(const std::vector<double>&)>& distance) {
  FitResult r;
  std::vector<double> step;
  for (const FitKey& k : keys) {
    r.values.push_back(0.5 * (k.lo + k.hi));
    step.push_back(0.25 * (k.hi - k.lo));
  }
  r.distance = distance(r.values);
  r.evaluations = 1;
  for (int halving = 0; halving <= 8; ++halving) {
    for (bool moved = true; moved;) {
      moved = false;
      for (std::size_t i = 0; i < keys.size(); ++i)
        for (const double sign : {1.0, -1.0}) {
          std::vector<double> x = r.values;
          x[i] = std::clamp(x[i] + sign * step[i], keys[i].lo, keys[i].hi);
          if (x[i] == r.values[i]) continue;
          const double d = distance(x);
          ++r.evaluations;
          if (d < r.distance) {
            r.values = x, r.distance = d, moved = true;
            break;
          }
        }
    }
    for (double& s : step) s *= 0.5;
  }
  return r;
}

}  // namespace mtp::sim
