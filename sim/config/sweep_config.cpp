#include "sim/config/sweep_config.h"

#include <algorithm>
#include <set>
#include <sstream>

#include "sim/config/config_toml.h"

namespace mtp::config {

namespace {

using detail::type_name;
using detail::where;

// A key a point sets: its dotted name, its value (or, in [sweep.axes], its array of values) and where
// its name stands in the file.
struct Leaf {
  std::string key;
  toml::node* node;
  toml::source_region at;
};

[[noreturn]] void fail_at(const Document& doc, const toml::source_region& at, const std::string& key,
                          const std::string& problem) {
  throw ConfigError(where(doc.file(), at) + ": key '" + key + "': " + problem);
}

void mark_used(Document::Impl& impl, const toml::node& n) {
  impl.used.insert(&n);
  if (const auto* t = n.as_table())
    for (auto&& [k, v] : *t) mark_used(impl, v);
  if (const auto* a = n.as_array())
    for (const auto& v : *a) mark_used(impl, v);
}

// The keys under `t` as dotted names (display.refresh_hz = ..., "display.refresh_hz" = ... and
// [sweep.axes.display] alike), in the order they stand in the file.
void leaves(toml::table& t, const std::string& prefix, std::vector<Leaf>& out) {
  for (auto&& [k, v] : t) {
    const std::string name = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (auto* sub = v.as_table())
      leaves(*sub, name, out);
    else
      out.push_back({name, &v, k.source()});
  }
}

std::vector<Leaf> ordered_leaves(toml::table& t) {
  std::vector<Leaf> out;
  leaves(t, "", out);
  std::stable_sort(out.begin(), out.end(), [](const Leaf& a, const Leaf& b) {
    return std::pair(a.at.begin.line, a.at.begin.column) < std::pair(b.at.begin.line, b.at.begin.column);
  });
  return out;
}

SweepPoint::Value value_of(const std::string& key, const toml::node& n) {
  SweepPoint::Value v;
  v.key = key;
  std::ostringstream os;
  n.visit([&](const auto& x) { os << x; });
  v.toml = os.str();
  v.shown = n.is_string() ? n.as_string()->get() : v.toml;
  if (const auto x = detail::as_number(n)) {
    v.is_number = true;
    v.number = *x;
  }
  return v;
}

toml::table& sweep_table(Document& doc) {
  toml::node* n = doc.impl().root.get("sweep");
  if (!n)
    throw ConfigError(doc.file().string() + ": no [sweep] table: mtpsim sweep runs the points it lists");
  if (!n->is_table())
    fail_at(doc, n->source(), "sweep", std::string("expected a table, got ") + type_name(*n));
  return *n->as_table();
}

struct Shape {
  std::vector<Leaf> axes;  // each an array of values
  std::vector<toml::table*> points;
  std::vector<std::uint64_t> seeds;
  std::size_t count = 0;
};

std::vector<std::uint64_t> read_seeds(Document& doc, const toml::node& n) {
  const auto* a = n.as_array();
  if (!a)
    fail_at(doc, n.source(), "sweep.seeds", std::string("expected an array of seeds, got ") + type_name(n));
  if (a->empty())
    fail_at(doc, n.source(), "sweep.seeds", "empty: give at least one seed, or leave seeds out");
  std::vector<std::uint64_t> seeds;
  for (const auto& s : *a) {
    const auto* i = s.as_integer();
    if (!i || i->get() < 0)
      fail_at(doc, s.source(), "sweep.seeds",
              std::string("a seed is an integer >= 0, got ") + (i ? std::to_string(i->get()) : type_name(s)));
    const auto seed = static_cast<std::uint64_t>(i->get());
    if (std::find(seeds.begin(), seeds.end(), seed) != seeds.end())
      fail_at(doc, s.source(), "sweep.seeds", "seed " + std::to_string(seed) + " is listed twice");
    seeds.push_back(seed);
  }
  return seeds;
}

Shape read_shape(Document& doc) {
  toml::table& t = sweep_table(doc);
  Shape s;
  for (auto&& [k, v] : t)
    if (k.str() != "axes" && k.str() != "points" && k.str() != "seeds")
      fail_at(doc, k.source(), "sweep." + std::string(k.str()),
              "unknown key (this table takes: axes points seeds)");
  toml::node* axes = t.get("axes");
  toml::node* points = t.get("points");
  if (axes && points)
    fail_at(doc, points->source(), "sweep.points",
            "a sweep has either [sweep.axes] or [[sweep.points]], not both");
  if (!axes && !points)
    fail_at(doc, t.source(), "sweep",
            "needs [sweep.axes] (\"table.key\" = [values], their product) or [[sweep.points]] (a table of "
            "\"table.key\" = value each)");
  if (const toml::node* seeds = t.get("seeds")) s.seeds = read_seeds(doc, *seeds);
  if (axes) {
    if (!axes->is_table())
      fail_at(doc, axes->source(), "sweep.axes", std::string("expected a table, got ") + type_name(*axes));
    s.axes = ordered_leaves(*axes->as_table());
    if (s.axes.empty()) fail_at(doc, axes->source(), "sweep.axes", "no axis: give \"table.key\" = [values]");
    s.count = 1;
    for (const Leaf& a : s.axes) {
      const std::string name = "sweep.axes." + a.key;
      if (std::count(a.key.begin(), a.key.end(), '.') == 0)
        fail_at(doc, a.at, name, "an axis is a key of a table: \"table.key\" = [values]");
      const auto* arr = a.node->as_array();
      if (!arr)
        fail_at(doc, a.at, name, std::string("an axis is an array of values, got ") + type_name(*a.node));
      if (arr->empty()) fail_at(doc, a.at, name, "empty axis: give at least one value");
      if (s.count > kMaxSweepPoints / arr->size())
        fail_at(doc, a.at, name, "the axes give more than " + std::to_string(kMaxSweepPoints) + " points");
      s.count *= arr->size();
    }
  } else {
    auto* arr = points->as_array();
    if (!arr || !arr->is_array_of_tables() || arr->empty())
      fail_at(doc, points->source(), "sweep.points", "expected one or more [[sweep.points]] tables");
    if (arr->size() > kMaxSweepPoints)
      fail_at(doc, points->source(), "sweep.points",
              "more than " + std::to_string(kMaxSweepPoints) + " points");
    for (std::size_t i = 0; i < arr->size(); ++i) {
      auto* pt = arr->get(i)->as_table();
      const std::string name = "sweep.points[" + std::to_string(i) + "]";
      const std::vector<Leaf> keys = ordered_leaves(*pt);
      if (keys.empty()) fail_at(doc, pt->source(), name, "an empty point: give \"table.key\" = value");
      for (const Leaf& l : keys)
        if (std::count(l.key.begin(), l.key.end(), '.') == 0)
          fail_at(doc, l.at, name + "." + l.key, "a point sets keys of tables: \"table.key\" = value");
      s.points.push_back(pt);
    }
    s.count = arr->size();
  }
  return s;
}

// The keys and value nodes of point `index`.
std::vector<Leaf> point_leaves(const Shape& s, std::size_t index) {
  std::vector<Leaf> out;
  if (!s.axes.empty()) {
    std::vector<std::size_t> digit(s.axes.size());
    std::size_t rest = index;
    for (std::size_t a = s.axes.size(); a-- > 0;) {
      const std::size_t n = s.axes[a].node->as_array()->size();
      digit[a] = rest % n;
      rest /= n;
    }
    for (std::size_t a = 0; a < s.axes.size(); ++a)
      out.push_back({s.axes[a].key, s.axes[a].node->as_array()->get(digit[a]), s.axes[a].at});
  } else {
    out = ordered_leaves(*s.points[index]);
  }
  return out;
}

}  // namespace

bool has_sweep(Document& doc) {
  return doc.impl().root.get("sweep") != nullptr;
}

SweepPlan read_sweep(Document& doc) {
  const Shape s = read_shape(doc);
  mark_used(doc.impl(), *doc.impl().root.get("sweep"));
  doc.impl().sweep_read = true;
  SweepPlan plan;
  plan.seeds = s.seeds;
  for (std::size_t i = 0; i < s.count; ++i) {
    SweepPoint p;
    for (const Leaf& l : point_leaves(s, i)) {
      p.values.push_back(value_of(l.key, *l.node));
      if (std::find(plan.keys.begin(), plan.keys.end(), l.key) == plan.keys.end()) plan.keys.push_back(l.key);
    }
    plan.points.push_back(std::move(p));
  }
  return plan;
}

void apply_sweep_point(Document& doc, std::size_t index) {
  const Shape s = read_shape(doc);
  if (index >= s.count)
    throw ConfigError(doc.file().string() + ": [sweep] has " + std::to_string(s.count) +
                      " points, not a point " + std::to_string(index));
  mark_used(doc.impl(), *doc.impl().root.get("sweep"));
  // The values are moved out of [sweep] (a move keeps their place in the file, which messages name); the
  // sweep table is read once, before.
  for (const Leaf& l : point_leaves(s, index)) {
    const std::string origin = where(doc.file(), l.at) + ": [sweep] point " + std::to_string(index);
    detail::place(doc.impl().root, l.key, std::move(*l.node), l.at, origin);
  }
  doc.impl().sweep_read = true;
}

void consume_sweep(Document& doc) {
  if (has_sweep(doc) && !doc.impl().sweep_read) read_sweep(doc);
}

std::string describe(const SweepPoint& p) {
  std::string out;
  for (const auto& v : p.values) out += (out.empty() ? "" : ", ") + v.key + " = " + v.toml;
  return out;
}

}  // namespace mtp::config
