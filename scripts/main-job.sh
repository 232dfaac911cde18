#!/usr/bin/env bash
# The main job: the paper's Section V reproduced by `wadc reproduce --profile quick` into
# runs/main/ (report.md with the figures and the claim table; docs/reproduce.md): test sets
# of 10 scenarios each, every shipped design on the 6th-order plant, the delay-compensated
# baselines, Table III, and VSC-Risk's worst scenario as DDS processes (grid_sim, five area
# agents, three VSC agents) in lockstep and in realtime with the WAMS links emulated in the
# transport. Also the open-loop modes (modes.txt).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out=runs/main
mkdir -p "$out"
wadc=build/bin/wadc
$wadc modes scenarios/cases/ieee68.yaml | tee "$out/modes.txt"
$wadc reproduce --profile quick --out "$out"
echo "results in $out/ (start with $out/report.md)"
