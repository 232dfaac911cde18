#!/usr/bin/env bash
# Trains the four designs of Table II (scenarios/train/{sg,vsc,sg-risk,vsc-risk}.yaml: L-BFGS,
# converged; minutes each) into runs/designs/, and ships them: scenarios/gains/<design>.csv
# with its .json metadata, its curve (<design>.curve.csv) and pool rebuilds
# (<design>.refreshes.csv), its own statistics of xi' (statistics/<design>/) and its
# evaluation by `wadc evaluate`'s defaults (<design>.evaluation.json); then the design table.
# The risk designs' c is 0.6 Rc of their neutral twin by `wadc evaluate` (see their files).
set -euo pipefail
cd "$(dirname "$0")/.."
wadc=${WADC:-build/bin/wadc}  # WADC: another build of the command
case=scenarios/cases/ieee68.yaml
runs=runs/designs
mkdir -p "$runs"
for design in sg vsc sg-risk vsc-risk; do
  $wadc train "scenarios/train/$design.yaml" --out "$runs/$design"
  cp "$runs/$design/K.csv" "scenarios/gains/$design.csv"
  cp "$runs/$design/K.json" "scenarios/gains/$design.json"
  cp "$runs/$design/curve.csv" "scenarios/gains/$design.curve.csv"
  cp "$runs/$design/refreshes.csv" "scenarios/gains/$design.refreshes.csv"
  rm -rf "scenarios/gains/statistics/$design"
  cp -r "$runs/$design/statistics" "scenarios/gains/statistics/$design"
  # c of the design's risk pair, so that L and lambda in the evaluation are the pair's.
  c=$(sed -n 's/^  c: *//p' "scenarios/train/${design%-risk}-risk.yaml")
  $wadc evaluate $case --gain "scenarios/gains/$design.csv" --c "$c" --json \
    > "scenarios/gains/$design.evaluation.json"
done
tools/design_table.py $wadc "$runs/table"
cp "$runs/table/table.md" scenarios/gains/design-table.md
cp "$runs/table/table.json" scenarios/gains/design-table.json
