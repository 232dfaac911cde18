#!/usr/bin/python3
"""DDS Security's cost in a lockstep run (issue 13's benchmark; docs/security.md).

Lockstep launches of scenarios/launch/equivalence.yaml (9 processes, 2000 steps), plain and
with --secure, alternating in one sitting so that both see the same machine: per run the
per-step wall time of grid_sim's loop (grid_sim.json's wall_per_step_ms) and the start-up
time from the launcher starting the processes to grid_sim's first step (the summary's
timeline_s.steps_began: participants made, authenticated and matched, every agent ready). Medians of
REPEATS runs each; the load average before and after; the figures in WORK_DIR/secure_bench.json.
Usage: bench/secure_bench.py WADC WORK_DIR [REPEATS] [DOMAIN]
"""
import json
import os
import pathlib
import shutil
import statistics
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "scenarios/launch/equivalence.yaml"


def launch(wadc, out, domain, secure):
    extra = ["--secure", str(secure)] if secure else []
    subprocess.run([wadc, "launch", str(SCENARIO), "--out", str(out), "--domain", str(domain), "--no-plot", *extra],
                   check=True, capture_output=True)
    summary = json.loads((out / "summary.json").read_text())
    grid = summary["grid_sim"]
    if grid["deadline_misses"]:
        print(f"    note: {out.name} missed {len(grid['deadline_misses'])} deadlines")
    return {"per_step_ms": grid["wall_per_step_ms"], "startup_s": summary["timeline_s"]["steps_began"]}


def main():
    wadc, work = sys.argv[1], pathlib.Path(sys.argv[2])
    repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    domain = int(sys.argv[4]) if len(sys.argv) > 4 else 69
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    folder = work / "security"
    subprocess.run([wadc, "security", "init", str(SCENARIO), "--out", str(folder)], check=True, capture_output=True)
    load_before = os.getloadavg()
    runs = {"plain": [], "secure": []}
    for r in range(repeats):
        for kind in ("plain", "secure"):
            figures = launch(wadc, work / f"{kind}{r}", domain, folder if kind == "secure" else None)
            runs[kind].append(figures)
            print(f"{kind} {r}: {figures['per_step_ms']:.3f} ms per step, start-up {figures['startup_s']:.2f} s")
            time.sleep(1)
    load_after = os.getloadavg()
    medians = {kind: {k: statistics.median(f[k] for f in runs[kind]) for k in ("per_step_ms", "startup_s")}
               for kind in runs}
    p, s = medians["plain"], medians["secure"]
    print(f"load average (1, 5, 15 min) before {load_before[0]:.2f} {load_before[1]:.2f} {load_before[2]:.2f}, "
          f"after {load_after[0]:.2f} {load_after[1]:.2f} {load_after[2]:.2f}; {os.cpu_count()} cores")
    print(f"per step (median of {repeats}): plain {p['per_step_ms']:.3f} ms, secure {s['per_step_ms']:.3f} ms "
          f"(+{s['per_step_ms'] - p['per_step_ms']:.3f} ms, x{s['per_step_ms'] / p['per_step_ms']:.2f})")
    print(f"start-up (median of {repeats}): plain {p['startup_s']:.2f} s, secure {s['startup_s']:.2f} s "
          f"(+{s['startup_s'] - p['startup_s']:.2f} s)")
    (work / "secure_bench.json").write_text(json.dumps(
        {"repeats": repeats, "load_before": load_before, "load_after": load_after, "cores": os.cpu_count(),
         "runs": runs, "medians": medians}, indent=2) + "\n")


if __name__ == "__main__":
    main()
