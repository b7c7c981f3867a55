#include "tracking/trace_generic.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "tracking/text_input.h"
#include "tracking/trace_error.h"

namespace mtp::tracking {

namespace {

using Format = GenericFormat;

// The columns a format reads, in a fixed order: time, then rotation, then position (if any).
std::vector<std::string> wanted_columns(const Format& f) {
  std::vector<std::string> c{f.time_column};
  if (f.rotation == Format::Rotation::quaternion)
    c.insert(c.end(), f.quat_columns.begin(), f.quat_columns.end());
  else
    c.insert(c.end(), f.euler_columns.begin(), f.euler_columns.end());
  if (!f.position_columns[0].empty()) c.insert(c.end(), f.position_columns.begin(), f.position_columns.end());
  return c;
}

bool is_index(const std::string& c) {
  return c.size() >= 2 && c[0] == '$';
}

Quat axis_rotation(char axis, double a) {
  const Vec3 v = axis == 'x' ? Vec3(1, 0, 0) : axis == 'y' ? Vec3(0, 1, 0) : Vec3(0, 0, 1);
  return quat_from_axis_angle(v, a);
}

// Builds a row from its wanted values (strings, as in the file); `fail` reports a located problem.
template <class Fail>
RawPose make_row(const Format& f, const std::vector<std::string>& names,
                 const std::vector<std::string_view>& v, std::int64_t line, Fail&& fail) {
  RawPose r;
  r.line = line;
  const auto t = parse_decimal_ns(v[0], f.time_unit_ns);
  if (!t) {
    const auto d = parse_double(v[0]);
    if (d && !std::isfinite(*d)) {
      r.time_ok = false;
    } else {
      fail("time column '" + names[0] + "' value '" + std::string(trim(v[0])) + "' is not a number" +
           (d ? " in range" : ""));
    }
  } else {
    r.t = TimePoint::from_ns(*t);
  }
  double x[7] = {0, 0, 0, 0, 0, 0, 0};
  for (std::size_t i = 1; i < v.size(); ++i) {
    const auto d = parse_double(v[i]);
    if (!d) fail("column '" + names[i] + "' value '" + std::string(trim(v[i])) + "' is not a number");
    x[i - 1] = *d;
  }
  std::size_t next = 4;
  if (f.rotation == Format::Rotation::quaternion) {
    r.q = Quat(x[0], x[1], x[2], x[3]);
  } else {
    next = 3;
    const double k = f.degrees ? kPi / 180.0 : 1.0, lim = f.degrees ? 360.0 : 2 * kPi;
    double ang[3];
    for (int a = 0; a < 3; ++a) {
      if (f.wrapped && std::isfinite(x[a]) && std::abs(x[a]) > lim * (1 + 1e-12))
        fail("column '" + names[1 + static_cast<std::size_t>(a)] + "' angle " + std::to_string(x[a]) +
             " is outside ±" + (f.degrees ? "360 deg" : "2π rad") +
             " (set wrapped = false for unwrapped angles)");
      ang[a] = f.euler_signs[static_cast<std::size_t>(a)] * x[a] * k;
    }
    Quat q(1, 0, 0, 0);
    for (char c : f.euler_order) q = q * axis_rotation(c, ang[c - 'x']);
    r.q = q;
  }
  if (!f.position_columns[0].empty()) r.p = Vec3(x[next], x[next + 1], x[next + 2]) * f.position_scale;
  r.q = f.axes.apply(r.q);
  r.p = f.axes.apply(r.p);
  return r;
}

std::vector<RawPose> read_delimited(const std::filesystem::path& file, const Format& f) {
  TextInput in(file);
  std::string_view line;
  for (int i = 0; i < f.skip_lines; ++i)
    if (!in.next(line))
      fail_at(file, in.line_number(),
              "the file ends within the " + std::to_string(f.skip_lines) + " lines to skip");
  const auto names = wanted_columns(f);
  std::vector<int> idx(names.size(), -1);
  std::vector<std::string_view> fields;
  auto is_comment = [&](std::string_view l) {
    return !f.comment.empty() && trim(l).rfind(f.comment, 0) == 0;
  };
  for (std::size_t i = 0; i < names.size(); ++i)
    if (is_index(names[i])) {
      const auto n = parse_int(std::string_view(names[i]).substr(1));
      if (!n || *n < 1) throw std::invalid_argument("column '" + names[i] + "': $N needs N >= 1");
      idx[i] = static_cast<int>(*n - 1);
    }
  if (f.header) {
    bool found = false;
    while (in.next(line)) {
      if (trim(line).empty() || is_comment(line)) continue;
      split_fields(line, f.delimiter, fields);
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (is_index(names[i])) continue;
        for (std::size_t c = 0; c < fields.size(); ++c)
          if (trim(fields[c]) == names[i]) idx[i] = static_cast<int>(c);
        if (idx[i] < 0) {
          std::string have;
          for (auto h : fields) have += (have.empty() ? "" : ", ") + std::string(trim(h));
          in.fail("the header has no column '" + names[i] + "' (it has: " + have + ")");
        }
      }
      found = true;
      break;
    }
    if (!found) fail_at(file, in.line_number(), "the header line is missing");
  } else {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (idx[i] < 0)
        throw std::invalid_argument("column '" + names[i] + "': without a header, name columns as $N");
  }
  std::size_t need = 0;
  for (int i : idx) need = std::max(need, static_cast<std::size_t>(i) + 1);
  std::vector<RawPose> rows;
  std::vector<std::string_view> v(names.size());
  while (in.next(line)) {
    if (trim(line).empty() || is_comment(line)) continue;
    split_fields(line, f.delimiter, fields);
    if (fields.size() < need)
      in.fail("expected at least " + std::to_string(need) + " fields, found " +
              std::to_string(fields.size()));
    for (std::size_t i = 0; i < names.size(); ++i) v[i] = fields[static_cast<std::size_t>(idx[i])];
    rows.push_back(make_row(f, names, v, in.line_number(), [&](const std::string& m) { in.fail(m); }));
  }
  return rows;
}

const nlohmann::json* lookup(const nlohmann::json& o, const std::string& dotted) {
  const nlohmann::json* cur = &o;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = dotted.find('.', start);
    const std::string key = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (cur->is_array()) {  // "p.0": an array element
      const auto i = parse_int(key);
      if (!i || *i < 0 || static_cast<std::size_t>(*i) >= cur->size()) return nullptr;
      cur = &(*cur)[static_cast<std::size_t>(*i)];
    } else {
      if (!cur->is_object()) return nullptr;
      const auto it = cur->find(key);
      if (it == cur->end()) return nullptr;
      cur = &*it;
    }
    if (dot == std::string::npos) return cur;
    start = dot + 1;
  }
}

std::int64_t line_of_byte(const std::string& text, std::size_t byte) {
  std::int64_t line = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

std::vector<RawPose> read_json(const std::filesystem::path& file, const Format& f) {
  TextInput in(file);
  const std::string& text = in.contents();
  const auto names = wanted_columns(f);
  for (const auto& n : names)
    if (is_index(n))
      throw std::invalid_argument("column '" + n + "': JSON columns are keys, not $N positions");
  std::vector<RawPose> rows;
  std::vector<std::string> values(names.size());
  std::vector<std::string_view> v(names.size());
  auto add = [&](const nlohmann::json& rec, std::int64_t line, const std::string& where) {
    auto fail = [&](const std::string& m) { fail_at(file, line, where + m); };
    if (!rec.is_object()) fail("a record is not a JSON object");
    for (std::size_t i = 0; i < names.size(); ++i) {
      const nlohmann::json* x = lookup(rec, names[i]);
      if (!x) fail("no key '" + names[i] + "'");
      if (x->is_number()) {
        values[i] = x->dump();
      } else if (x->is_string()) {
        values[i] = x->get<std::string>();  // "NaN", "1.5": parsed like text
      } else if (x->is_null()) {
        values[i] = "nan";  // JSON has no NaN; writers emit null for it
      } else {
        fail("key '" + names[i] + "' is not a number");
      }
      v[i] = values[i];
    }
    rows.push_back(make_row(f, names, v, line, fail));
  };
  const std::size_t first = text.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  if (first == std::string::npos) fail_at(file, 0, "empty file: no JSON records");
  const bool whole = text[first] == '[' || !f.records_key.empty();
  if (whole) {
    nlohmann::json doc;
    try {
      doc = nlohmann::json::parse(text.begin() + static_cast<std::ptrdiff_t>(first), text.end());
    } catch (const nlohmann::json::parse_error& e) {
      fail_at(file, line_of_byte(text, first + e.byte - 1), std::string("invalid JSON: ") + e.what());
    }
    const nlohmann::json* arr = &doc;
    if (!f.records_key.empty()) {
      arr = lookup(doc, f.records_key);
      if (!arr) fail_at(file, 0, "no key '" + f.records_key + "' (records_key) in the JSON document");
    }
    if (!arr->is_array()) fail_at(file, 0, "the JSON records are not an array");
    std::int64_t k = 0;
    for (const auto& rec : *arr) {
      ++k;
      add(rec, 0, "record " + std::to_string(k) + ": ");
    }
    return rows;
  }
  std::string_view line;
  while (in.next(line)) {
    if (trim(line).empty()) continue;
    nlohmann::json rec;
    try {
      rec = nlohmann::json::parse(line);
    } catch (const nlohmann::json::parse_error& e) {
      in.fail(std::string("invalid JSON line: ") + e.what());
    }
    add(rec, in.line_number(), "");
  }
  return rows;
}

}  // namespace

void check_format(const GenericFormat& f) {
  if (f.rotation == Format::Rotation::euler) {
    if (f.euler_order.size() != 3) throw std::invalid_argument("euler_order must name 3 axes, like \"yxz\"");
    for (char c : f.euler_order)
      if (c < 'x' || c > 'z')
        throw std::invalid_argument("euler_order '" + f.euler_order + "': axes are x, y, z");
    if (f.euler_order[0] == f.euler_order[1] || f.euler_order[1] == f.euler_order[2])
      throw std::invalid_argument("euler_order '" + f.euler_order + "': consecutive axes must differ");
    for (double s : f.euler_signs)
      if (s != 1 && s != -1) throw std::invalid_argument("euler_signs are 1 or -1");
  }
  const auto names = wanted_columns(f);
  for (const auto& n : names)
    if (n.empty()) throw std::invalid_argument("a column name is empty");
  const bool any_pos =
      !f.position_columns[0].empty() || !f.position_columns[1].empty() || !f.position_columns[2].empty();
  if (any_pos &&
      (f.position_columns[0].empty() || f.position_columns[1].empty() || f.position_columns[2].empty()))
    throw std::invalid_argument("position columns: name all three or none");
  if (f.time_unit_ns <= 0) throw std::invalid_argument("time unit must be positive");
  if (!(f.position_scale > 0)) throw std::invalid_argument("position_scale must be > 0");
}

PoseTrace read_generic(const std::filesystem::path& file, const GenericFormat& f,
                       const ValidationPolicy& policy) {
  check_format(f);
  std::vector<RawPose> rows = f.layout == Format::Layout::json ? read_json(file, f) : read_delimited(file, f);
  if (rows.empty()) fail_at(file, 0, "no data rows");
  if (f.rotation == Format::Rotation::euler) {
    // A quaternion built from angles has no sign of its own (yaw 179.5 and -176 deg give nearly opposite
    // ones): continue the previous row's hemisphere. This is not a repair of the data.
    for (std::size_t i = 1; i < rows.size(); ++i)
      if (glm::dot(rows[i - 1].q, rows[i].q) < 0) rows[i].q = -rows[i].q;
  }
  if (f.time_origin == Format::TimeOrigin::first_sample) {
    const TimePoint t0 = rows.front().t;
    for (RawPose& r : rows) r.t = TimePoint::origin() + (r.t - t0);
  }
  return validate_poses(rows, policy, file, "generic");
}

}  // namespace mtp::tracking
