#!/usr/bin/env bash
# Fly one half of the envelope suite (every file of scenarios/suites/ that is split)
# on one set of workers and print its tables and the issue-10 targets
# (scripts/suite_table.py).
#   bash scripts/suite.sh validation [OUT]   # or: tuning (held_out: validation's old name)
set -euo pipefail
half=${1:?usage: scripts/suite.sh tuning|validation [OUT]}
out=${2:-out/suite}
repo=$(cd "$(dirname "$0")/.." && pwd)
suites=(envelope paper_roll faults delta_b c172x)
"$repo/.venv/bin/nfc" sweep "${suites[@]/#/suites/}" --half "$half" --out "$out/$half" \
  --no-plots --quiet --workers "${WORKERS:-2}" > /dev/null
"$repo/.venv/bin/python" "$repo/scripts/suite_table.py" "${suites[@]/#/$out/$half/}"
