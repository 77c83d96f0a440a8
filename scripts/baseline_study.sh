#!/usr/bin/env bash
# Issue 10's diagnosis of max |beta| on the envelope (README, "What sets max |beta|"): fly
# the tuning half of the envelope suite with other baselines under the shipped GRBFN
# settings -- K_p, B_0 and P designed at 55 and 60 m/s (the paper's: 70), and gain
# schedules on alpha -- and compare each with P at the paper's design point.
#   bash scripts/baseline_study.sh [OUT]
set -euo pipefail
out=${1:-out/baseline_study}
repo=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
suites="$repo/scenarios/suites"
# name, controllers, the scenario's controller: block; the paper's design point last
variants=(
  "design_55|p, grbf|design: {vt_mps: 55}"
  "design_60|p, grbf|design: {vt_mps: 60}"
  "alpha_schedule_60|p_sched, grbf_sched|schedule: {vt_mps: [60, 70, 100, 160], variable: alpha_deg}"
  "alpha_schedule_55|p_sched, grbf_sched|schedule: {vt_mps: [55, 60, 70, 100, 160], variable: alpha_deg}"
  "design_70|p, grbf|design: {vt_mps: 70}"
)
dirs=()
for variant in "${variants[@]}"; do
  IFS='|' read -r name controllers block <<< "$variant"
  { cat "$suites/envelope_roll.yaml"; printf 'controller:\n  %s\n' "$block"; } > "$work/$name.yaml"
  sed -e "s#^base: envelope_roll.yaml#base: $work/$name.yaml#" \
      -e "s/^controllers:.*/controllers: [$controllers]/" -e "s/^name: envelope/name: envelope-$name/" \
      "$suites/envelope.yaml" > "$work/envelope_$name.yaml"
  "$repo/.venv/bin/nfc" sweep "$work/envelope_$name.yaml" --half tuning --out "$out/$name" \
    --no-plots --quiet --workers "${WORKERS:-2}" > /dev/null
  dirs+=("$out/$name")
done
"$repo/.venv/bin/python" "$repo/scripts/baseline_table.py" "${dirs[@]}"
