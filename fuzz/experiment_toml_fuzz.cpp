// An experiment file (sim/experiment.h load_experiment: toml++ through sim/config.h, then every table's
// reader, [motion], [tracker] and check_all_used). Written to a file in a scratch folder, so a trace
// `path` resolves there (and is normally missing: a clean error).
//
// Known and excluded (fixed on another branch): a line of ~40 000 dotted key parts (80 KB) overflows
// the stack in toml++'s recursive parser; scripts/fuzz.sh caps this target's inputs (-max_len) below it.
#include "fuzz_support.h"
#include "sim/experiment.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mtp;
  const auto file = fuzz::write_input("experiment.toml", data, size);
  fuzz::guarded([&] {
    const sim::ExperimentSpec s = sim::load_experiment(file);
    MTPSIM_FUZZ_CHECK(s.duration > Duration::zero());
    MTPSIM_FUZZ_CHECK(s.warmup < s.duration);
    MTPSIM_FUZZ_CHECK(s.motion.truth != nullptr);
    MTPSIM_FUZZ_CHECK(!s.name.empty());
  });
  return 0;
}
