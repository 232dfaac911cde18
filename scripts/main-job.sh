#!/usr/bin/env bash
# The default experiment on the IEEE 68-bus case, results in runs/main/:
#  - the open-loop modes (modes.txt, modes.json);
#  - scenarios/launch/default.yaml as a distributed run: grid_sim, 5 area agents and
#    3 VSC agents over Fast DDS in lockstep, the shipped VSC-Risk gain, WAMS delays up to
#    0.1 s (launch/: trajectory.csv, summary.json, frequency.png, every process's log);
#  - the same scenario in one process (simulate/), which gives the same trajectory.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out=runs/main
mkdir -p "$out"
wadc=build/bin/wadc
$wadc modes scenarios/cases/ieee68.yaml | tee "$out/modes.txt"
$wadc modes scenarios/cases/ieee68.yaml --json > "$out/modes.json"
$wadc launch scenarios/launch/default.yaml --out "$out/launch"
$wadc simulate scenarios/launch/default.yaml --out "$out/simulate"
echo "results in $out/"
