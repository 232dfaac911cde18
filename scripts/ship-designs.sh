#!/usr/bin/env bash
# Trains the shipped designs (L-BFGS, converged; 5 s to 2 min each) into runs/designs/ and ships
# them: scenarios/gains/<design>.csv with its .json metadata, its curve (<design>.curve.csv)
# and pool rebuilds (<design>.refreshes.csv), its own statistics of xi' (statistics/<design>/)
# and its evaluation by `wadc evaluate`'s defaults (<design>.evaluation.json); then, when
# Table II's four were shipped, the design table.
#   scripts/ship-designs.sh              the four of Table II (scenarios/train/), the paper's
#                                        offline-statistics risk designs beside them, and
#                                        Section V's extra designs (scenarios/train/extra/:
#                                        VSC-Risk at c = 0.2, 0.4 and 0.8 Rc(VSC), VSC-Risk-PL,
#                                        VSC-Risk with statistics at 0.2 s delays, and the same
#                                        in the offline formulation)
#   scripts/ship-designs.sh vsc-risk-pl  the designs named
# The risk designs' c is 0.6 Rc of their neutral twin by `wadc evaluate` (see their files).
set -euo pipefail
cd "$(dirname "$0")/.."
wadc=${WADC:-build/bin/wadc}  # WADC: another build of the command
case=scenarios/cases/ieee68.yaml
runs=runs/designs
mkdir -p "$runs"
designs=("$@")
[ ${#designs[@]} -gt 0 ] || designs=(sg vsc sg-risk vsc-risk sg-risk-offline vsc-risk-offline
  vsc-risk-c0.2 vsc-risk-c0.4 vsc-risk-c0.8 vsc-risk-pl vsc-risk-offline-c0.2 vsc-risk-offline-c0.4
  vsc-risk-offline-c0.8 vsc-risk-offline-pl vsc-risk-h0.2 vsc-risk-offline-h0.2)
scenario_of() { [ -f "scenarios/train/$1.yaml" ] && echo "scenarios/train/$1.yaml" || echo "scenarios/train/extra/$1.yaml"; }
# The training scenario whose c the evaluation uses, so that L and lambda are the pair's.
judge_of() { case $1 in sg|vsc) echo "scenarios/train/$1-risk.yaml" ;; *) scenario_of "$1" ;; esac; }
for design in "${designs[@]}"; do
  $wadc train "$(scenario_of "$design")" --out "$runs/$design"
  cp "$runs/$design/K.csv" "scenarios/gains/$design.csv"
  cp "$runs/$design/K.json" "scenarios/gains/$design.json"
  cp "$runs/$design/curve.csv" "scenarios/gains/$design.curve.csv"
  cp "$runs/$design/refreshes.csv" "scenarios/gains/$design.refreshes.csv"
  rm -rf "scenarios/gains/statistics/$design"
  cp -r "$runs/$design/statistics" "scenarios/gains/statistics/$design"
  c=$(sed -n 's/^  c: *//p' "$(judge_of "$design")")
  $wadc evaluate $case --gain "scenarios/gains/$design.csv" --c "$c" --json \
    > "scenarios/gains/$design.evaluation.json"
done
if printf '%s\n' "${designs[@]}" | grep -qx vsc-risk; then
  tools/design_table.py $wadc "$runs/table"
  cp "$runs/table/table.md" scenarios/gains/design-table.md
  cp "$runs/table/table.json" scenarios/gains/design-table.json
fi
