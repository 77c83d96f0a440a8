#!/usr/bin/env bash
# Issue 10's diagnosis of max |beta| on the envelope and the choice of the GRBFN's inner
# loop (docs/decisions.md, "The inner loop at 0.86 of the design speed"): fly the tuning half of the envelope suite with
# other baselines under the shipped GRBFN settings -- K_p, B_0 and P designed at 0.79,
# 0.82 and 0.86 times the 70 m/s design speed (inner.speed_ratio; 55, 57.5 and 60 m/s),
# scaled on q_bar or not (inner.qbar_exponent), gain schedules on alpha, and the paper's
# design point -- and compare each with its own baseline and with P at the paper's
# design point.
#   bash scripts/baseline_study.sh [OUT]
set -euo pipefail
out=${1:-out/baseline_study}
repo=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
suites="$repo/scenarios/suites"
# name, controllers, the scenario's controller: block; the paper's design point last
variants=(
  "inner_0.79|p_inner, grbf|inner: {speed_ratio: 0.786}"
  "inner_0.79_m0.1|p_inner, grbf|inner: {speed_ratio: 0.786, qbar_exponent: 0.1}"
  "inner_0.79_m0.3|p_inner, grbf|inner: {speed_ratio: 0.786, qbar_exponent: 0.3}"
  "inner_0.79_m1|p_inner, grbf|inner: {speed_ratio: 0.786, qbar_exponent: 1}"
  "inner_0.82|p_inner, grbf|inner: {speed_ratio: 0.821}"
  "inner_0.82_m0.1|p_inner, grbf|inner: {speed_ratio: 0.821, qbar_exponent: 0.1}"
  "inner_0.86|p_inner, grbf|inner: {speed_ratio: 0.857}"
  "inner_0.86_m0.3|p_inner, grbf|inner: {speed_ratio: 0.857, qbar_exponent: 0.3}"
  "inner_0.86_m1|p_inner, grbf|inner: {speed_ratio: 0.857, qbar_exponent: 1}"
  "alpha_schedule_60|p_sched, grbf_sched|schedule: {vt_mps: [60, 70, 100, 160], variable: alpha_deg}"
  "alpha_schedule_55|p_sched, grbf_sched|schedule: {vt_mps: [55, 60, 70, 100, 160], variable: alpha_deg}"
  "design_70|p, grbf|inner: {speed_ratio: 1}"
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
