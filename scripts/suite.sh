#!/usr/bin/env bash
# Fly one half of the envelope suite (every file of scenarios/suites/ that is split)
# and print its tables and the issue-10 targets (scripts/suite_table.py).
#   bash scripts/suite.sh held_out [OUT]     # or: tuning
set -euo pipefail
half=${1:?usage: scripts/suite.sh tuning|held_out [OUT]}
out=${2:-out/suite}
repo=$(cd "$(dirname "$0")/.." && pwd)
nfc="$repo/.venv/bin/nfc"
dirs=()
for suite in envelope paper_roll faults delta_b c172x; do
  "$nfc" sweep "suites/$suite" --half "$half" --out "$out/$half/$suite" --no-plots --quiet \
    --workers "${WORKERS:-2}" > /dev/null
  dirs+=("$out/$half/$suite")
done
"$repo/.venv/bin/python" "$repo/scripts/suite_table.py" "${dirs[@]}"
