// sweep_config.h: an experiment file's [sweep]: the points a sweep runs, each the file with some keys set.
// Models: [sweep.axes] ("table.key" = [values], their cartesian product, the last axis fastest) or
// [[sweep.points]] (tables of "table.key" = value, in order), and seeds (each point run once per seed; none:
// the experiment's own). A point's values are placed in the document as --set's are, but located in the
// file and resolving paths from its folder (they are the file's words).
// Ignores: what the keys mean: a point is read and checked by the experiment's readers like any file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sim/config/config.h"

namespace mtp::config {

// The most points one [sweep] may expand to.
inline constexpr std::size_t kMaxSweepPoints = 100000;

struct SweepPoint {
  // Each key the point sets with its value: `toml` as TOML writes it, `shown` for a table (a string
  // without its quotes), `number` when it is one.
  struct Value {
    std::string key, toml, shown;
    bool is_number = false;
    double number = 0;
  };
  std::vector<Value> values;
};

struct SweepPlan {
  std::vector<std::string> keys;     // every key a point sets, in the order first set
  std::vector<SweepPoint> points;    // axes: the product, the last axis fastest; points: as listed
  std::vector<std::uint64_t> seeds;  // empty: each point once, with the experiment's own seed
};

// Whether the document has a [sweep] table.
bool has_sweep(Document& doc);
// Reads and checks [sweep] (a located ConfigError for an unknown key, an empty or misshapen axis, a point
// that is not a table of table.key values, bad seeds) and marks its keys read, recording none of them
// in as_read(): a point's summary.json holds its own config, not the sweep's.
SweepPlan read_sweep(Document& doc);
// Places point `index` of the document's [sweep] (read_sweep's order) into its keys.
void apply_sweep_point(Document& doc, std::size_t index);
// A run's reading of the file: checks [sweep] once (read_sweep), unless a point was applied already.
void consume_sweep(Document& doc);
// "display.refresh_hz = 60, app.render_time_ms = 4".
std::string describe(const SweepPoint& p);

}  // namespace mtp::config
