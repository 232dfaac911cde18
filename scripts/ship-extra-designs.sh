#!/usr/bin/env bash
# Trains the extra designs of Section V (scenarios/train/extra/: VSC-Risk at the risk
# tolerances c = 0.4 and 0.8 Rc(VSC) for Fig. 10, and VSC-Risk-PL trained with 5 % packet
# loss for Figs. 13-14; L-BFGS, minutes each) into runs/extra/, and ships each as
# scenarios/gains/<design>.csv with its .json, curve, pool rebuilds, own statistics and its
# evaluation by `wadc evaluate`'s defaults (VSC-Risk-PL's with --loss 0.05), as
# scripts/ship-designs.sh does for the four designs of Table II.
set -euo pipefail
cd "$(dirname "$0")/.."
wadc=${WADC:-build/bin/wadc}  # WADC: another build of the command
case=scenarios/cases/ieee68.yaml
runs=runs/extra
mkdir -p "$runs"
for design in vsc-risk-c0.4 vsc-risk-c0.8 vsc-risk-pl; do
  [ -f "$runs/$design/K.csv" ] || $wadc train "scenarios/train/extra/$design.yaml" --out "$runs/$design"
  for f in K.csv:csv K.json:json curve.csv:curve.csv refreshes.csv:refreshes.csv; do
    cp "$runs/$design/${f%%:*}" "scenarios/gains/$design.${f##*:}"
  done
  rm -rf "scenarios/gains/statistics/$design"
  cp -r "$runs/$design/statistics" "scenarios/gains/statistics/$design"
  c=$(sed -n 's/^  c: *//p' "scenarios/train/extra/$design.yaml")
  loss=$(sed -n 's/^  statistics: .*loss: \([0-9.]*\).*/\1/p' "scenarios/train/extra/$design.yaml")
  $wadc evaluate $case --gain "scenarios/gains/$design.csv" --c "$c" --loss "$loss" --json \
    > "scenarios/gains/$design.evaluation.json"
done
