#!/bin/sh
# Rewrites README.md's key table (the lines between <!-- keys:begin ... --> and <!-- keys:end -->) with
# the output of `mtpsim keys`, which prints the keys as the readers in sim/config ask for them.
# Usage: scripts/update-readme-keys.sh [MTPSIM]   (default: build/release/sim/mtpsim; build it first)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
mtpsim=${1:-$root/build/release/sim/mtpsim}
table=$(mktemp)
trap 'rm -f "$table" "$table.readme"' EXIT
"$mtpsim" keys > "$table"
awk -v table="$table" '
  /^<!-- keys:end -->/ { skipping = 0 }
  !skipping { print }
  /^<!-- keys:begin/ { while ((getline line < table) > 0) print line; skipping = 1 }
' "$root/README.md" > "$table.readme"
grep -q '^<!-- keys:end -->' "$table.readme" || { echo "README.md has no keys:begin/keys:end markers" >&2; exit 1; }
cat "$table.readme" > "$root/README.md"
