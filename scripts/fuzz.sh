#!/usr/bin/env bash
# Builds the libFuzzer targets (cmake --preset fuzz: clang 14, ASan + UBSan), assembles their seed
# corpora (tests/data, experiments/ and the real recordings in ../shared or $MTPSIM_SHARED_DIR) and runs
# each target in turn for SECONDS (default 10), one process at a time. Prints executions and exec/s per
# target; fails if any target crashed, hung, ran out of memory or broke an invariant (the input is kept
# in build/fuzz/artifacts/<target>/). The corpora grow across runs in build/fuzz/corpus/<target>.
#
#   scripts/fuzz.sh               # the bounded run CI does (10 s per target)
#   scripts/fuzz.sh 600           # the long run: 10 minutes per target
#   scripts/fuzz.sh 60 usbmon_fuzz vive_hid_fuzz   # some targets only
#
# Reproduce a finding: build/fuzz/fuzz/<target> build/fuzz/artifacts/<target>/crash-...
set -euo pipefail
cd "$(dirname "$0")/.."

secs=${1:-10}
shift || true
case $secs in
  '' | *[!0-9]* | 0) echo "usage: scripts/fuzz.sh [SECONDS_PER_TARGET >= 1] [TARGET...]" >&2 && exit 2 ;;
esac
all=(experiment_toml_fuzz nasrabadi_fuzz generic_csv_fuzz generic_json_fuzz libsurvive_fuzz euroc_fuzz
  canonical_fuzz usbmon_fuzz vive_hid_fuzz vive_config_fuzz obj_fuzz)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")

shared=${MTPSIM_SHARED_DIR:-../shared}
if [ ! -d "$shared/traces/public" ]; then
  echo "fuzz.sh: $shared/traces/public is absent: seeds from tests/data only" >&2
  shared=
fi

build=build/fuzz
t0=$(date +%s)
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
echo "fuzz.sh: build took $(($(date +%s) - t0)) s"

python3 scripts/fuzz_seeds.py . "$build/corpus" "$shared"
mkdir -p "$build/logs"

# Limits: an input that makes a parser allocate more than malloc_limit at once, or hold more than the
# RSS limit, or run longer than the timeout, is a finding. -max_len=16384 keeps the TOML target below
# the toml++ deep-recursion crash (~40 000 dotted key parts, 80 KB; under ASan already 64 KB; being
# fixed on another branch), so the fuzzer spends no time on it.
common=(-max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=512 -print_final_stats=1)
failed=()
printf '%-22s %12s %9s %s\n' target executions exec/s result
for t in "${targets[@]}"; do
  opts=(-max_len=65536)
  case $t in
    experiment_toml_fuzz) opts=(-max_len=16384 -dict=fuzz/experiment_toml.dict) ;;
  esac
  mkdir -p "$build/corpus/$t" "$build/artifacts/$t"
  log=$build/logs/$t.log
  rc=0
  "$build/fuzz/$t" "${common[@]}" "${opts[@]}" -artifact_prefix="$build/artifacts/$t/" \
    "$build/corpus/$t" >"$log" 2>&1 || rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  result=ok
  if [ "$rc" -ne 0 ]; then
    result="FAILED (exit $rc): $(grep -m1 -E 'ERROR:|FUZZ FINDING|runtime error|Test unit written' "$log" || true)"
    failed+=("$t")
  fi
  printf '%-22s %12s %9s %s\n' "$t" "${runs:-?}" "${rate:-?}" "$result"
done
echo "fuzz.sh: ${#targets[@]} targets, ${secs} s each, $(($(date +%s) - t0)) s in all; logs in $build/logs"
if [ ${#failed[@]} -gt 0 ]; then
  for t in "${failed[@]}"; do
    echo "== $t: tail of $build/logs/$t.log" >&2
    tail -40 "$build/logs/$t.log" >&2
  done
  exit 1
fi
