#!/usr/bin/env bash
# Build the wheel, install it into a fresh venv, and run the shipped aircraft and
# scenarios from a directory outside the checkout (nfc must not need the repository).
set -euo pipefail
python=${1:-python3}
repo=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$repo/.venv/bin/pip" wheel --quiet --no-deps --wheel-dir "$work/dist" "$repo"
"$python" -m venv "$work/venv"
"$work/venv/bin/pip" install --quiet "$work"/dist/nfc-*.whl
cd "$work"
nfc="$work/venv/bin/nfc"
"$nfc" list
"$nfc" trim --aircraft f16_tp1538 --vt-mps 152.4 --alt-m 1000 --json > trim.json
"$nfc" run doublet --out run-doublet
"$nfc" run stability_axis_roll --out run-roll --controller p
"$nfc" reproduce --out results --no-plots
test -s results/report.md && test -s results/grbf/timeseries.csv
# The shipped ledger of draws is found beside the installed suites; a draw of one's
# own goes into a ledger outside site-packages.
"$nfc" run suites/envelope --draw 44683 --sample 0 --controller p --out run-drawn
"$nfc" draw suites/envelope --seed 46703 --purpose "wheel check" --ledger draws.yaml
test -s draws.yaml
echo "wheel check passed: installed nfc ran trim, run, reproduce and draw from $work"
