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
# The example controllers are not in the wheel: asked for by module, one line says where
# they are; given by path, the repository's example flies with the installed nfc.
set +e
"$nfc" run pid_doublet --controller examples.pid_controller:PidController --out run-example \
    2> example.err
code=$?
set -e
test "$code" = 2
test "$(wc -l < example.err)" = 1
grep -q "path/to/pid_controller.py:PidController" example.err
"$nfc" run pid_doublet --controller "$repo/examples/pid_controller.py:PidController" \
    --out run-example
echo "wheel check passed: installed nfc ran trim, run, reproduce, draw and the example controller from $work"
