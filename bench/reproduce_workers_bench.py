#!/usr/bin/python3
"""The sweep stage of `wadc reproduce --profile quick` in-process against `--workers 2`
(issue 11: the sweeps on scenario workers over DDS).

REPEATS times each, alternating, in one sitting: a fresh quick run without the DDS stage and
the report (neither changes with --workers), its sweep stage's wall time read from the
run's manifest.json (stage_wall_s.sweeps), and the CPU seconds of the whole run with its
workers (less sensitive than wall time to what else loads a shared machine; the stages
other than the sweeps are the same work in both). Prints every time, the medians and the
ratio, and checks that the tables of every run agree but for wall_s.
Usage: bench/reproduce_workers_bench.py WADC WORK_DIR [REPEATS] [DOMAIN]
"""
import json
import pathlib
import resource
import shutil
import statistics
import subprocess
import sys


def cpu_seconds():
    """User and system time of every child waited for (reproduce waits for its workers)."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def sweep_seconds(wadc, out, extra):
    """The sweep stage's wall time and the whole run's CPU time."""
    shutil.rmtree(out, ignore_errors=True)
    cpu = cpu_seconds()
    subprocess.run([wadc, "reproduce", "--profile", "quick", "--no-dds", "--no-report", "--out", str(out), *extra],
                   check=True, capture_output=True)
    wall = json.loads((out / "manifest.json").read_text())["stage_wall_s"]["sweeps"]
    return wall, cpu_seconds() - cpu


def tables(out):
    return {f.name: [line.rsplit(",", 1)[0] for line in f.read_text().splitlines()]
            for f in sorted((out / "results").glob("*.csv"))}


def main():
    wadc, work = sys.argv[1], pathlib.Path(sys.argv[2])
    repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    domain = sys.argv[4] if len(sys.argv) > 4 else "60"
    variants = {"in-process": [], "--workers 2": ["--workers", "2", "--domain", domain]}
    times = {name: [] for name in variants}
    cpu = {name: [] for name in variants}
    reference = None
    for n in range(repeats):
        for name, extra in variants.items():
            out = work / f"{name.strip('-').replace(' ', '')}-{n}"
            wall, used = sweep_seconds(wadc, out, extra)
            times[name].append(wall)
            cpu[name].append(used)
            reference = reference or tables(out)
            if tables(out) != reference:
                sys.exit(f"{out}: the tables differ from the first run's")
            print(f"{name}: sweeps {wall:.1f} s wall, run {used:.1f} s CPU", flush=True)
            shutil.rmtree(out, ignore_errors=True)
    for label, measured in (("sweeps wall", times), ("run CPU", cpu)):
        base = statistics.median(measured["in-process"])
        for name, t in measured.items():
            print(f"{label}, {name}: median {statistics.median(t):.1f} s of {', '.join(f'{x:.1f}' for x in t)}"
                  f" ({statistics.median(t) / base:.2f} x in-process)")


if __name__ == "__main__":
    main()
