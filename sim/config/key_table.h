// key_table.h: every key of an experiment file: what `mtpsim keys` prints and README.md's key table holds.
// Models: the readers (sim/config/*_config.cpp) as the one source: each getter call names its key, takes
// its default from the config struct, states its range and meaning and its condition
// (config::Table::applies_when), recorded by an attached config::Schema.
// Ignores: keys no document of experiment_keys() reaches (a test checks that every key of the example
// experiments and of the test corpus is listed).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "sim/config/config.h"

namespace mtp::sim {

// Runs the readers over a set of small documents that between them select every variant (each [motion]
// kind and trace format, each generic rotation, each render cost, tracker kind and fusion filter, the
// FOV form of [metrics]), so kind-specific keys are listed with the condition they apply under.
// Every key, grouped by table (a sub-table after its parent), in the order the readers ask for them.
// Throws std::logic_error when a reader refuses one of the documents, or states one key in two ways.
std::vector<config::KeySpec> experiment_keys();

// The tables of `keys`, in their order ("experiment", ..., "motion.generic").
std::vector<std::string> key_tables(const std::vector<config::KeySpec>& keys);

// A Markdown table: | table | key | type | default | allowed | applies when | meaning |. With `table`,
// only that table and its sub-tables ("motion" includes "motion.generic").
std::string keys_markdown(const std::vector<config::KeySpec>& keys, std::string_view table = {});

// The keys `name` names: a table and its sub-tables ("tracker" includes "tracker.imu"), else one key as
// TABLE.KEY ("display.refresh_hz": each condition it is read under); empty when it names neither.
std::vector<config::KeySpec> keys_named(const std::vector<config::KeySpec>& keys, std::string_view name);

// A JSON array, one object a key: table, key, type, default (as TOML writes it, or "required" or
// "none"), allowed, applies_when, meaning (each a string, "" for none).
std::string keys_json(const std::vector<config::KeySpec>& keys);

}  // namespace mtp::sim
