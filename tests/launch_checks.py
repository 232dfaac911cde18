#!/usr/bin/python3
"""The distributed run equals the in-process one (tests/CMakeLists.txt: launch.equivalence).

Runs `wadc simulate` and `wadc launch` of scenarios/launch/equivalence.yaml (9 processes in
lockstep, delays U[0, 0.1 s], 5 % loss, one seed), then checks:
  - the two trajectory.csv agree within 1e-9 in every column and row;
  - the launch left no process and no Fast DDS shared-memory file behind;
  - the losses the actuators saw are Bernoulli(0.05): the overall rate within 4 sigma;
  - every applied delay lies in [0, 0.1 s] and no step missed its deadline.
Usage: launch_checks.py WADC SCENARIO WORK_DIR DOMAIN
"""
import csv
import json
import math
import pathlib
import shutil
import subprocess
import sys

from dds_test_support import expect_nothing_left, fail, shm_files


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(v) for v in r] for r in rows[1:]]




def main():
    wadc, scenario, work, domain = sys.argv[1:5]
    work = pathlib.Path(work)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    subprocess.run([wadc, "simulate", scenario, "--out", str(work / "sim"), "--no-plot"], check=True)
    shm_before = shm_files()
    launch = subprocess.run([wadc, "launch", scenario, "--out", str(work / "dds"), "--domain", domain,
                             "--no-plot"], timeout=600)
    if launch.returncode != 0:
        fail(f"wadc launch exited with {launch.returncode}")

    header_a, a = read_csv(work / "sim" / "trajectory.csv")
    header_b, b = read_csv(work / "dds" / "trajectory.csv")
    if header_a != header_b or len(a) != len(b):
        fail(f"trajectories differ in shape: {len(a)} vs {len(b)} rows")
    worst, where = 0.0, None
    for r, (ra, rb) in enumerate(zip(a, b)):
        for c, (va, vb) in enumerate(zip(ra, rb)):
            if abs(va - vb) > worst:
                worst, where = abs(va - vb), (r, header_a[c])
    print(f"max |simulate - launch| = {worst:.3g} over {len(a)} rows x {len(header_a)} columns")
    if worst > 1e-9:
        fail(f"difference {worst} at row {where[0]}, column {where[1]}")

    expect_nothing_left(work / "dds", shm_before)

    summary = json.loads((work / "dds" / "summary.json").read_text())
    if summary["grid_sim"]["deadline_misses"]:
        fail(f"deadline misses: {summary['grid_sim']['deadline_misses'][:5]}")
    lost = used = 0
    for agent in pathlib.Path(work / "dds").glob("*-*.json"):
        for actuator in json.loads(agent.read_text())["actuators"]:
            for link in actuator["links"]:
                if not 0.0 <= link["delay_s"] <= 0.1 + 1e-12:
                    fail(f"{agent.name}: delay {link['delay_s']} outside [0, 0.1] s")
                if link["generator"] + ".dV" != actuator["node"]:  # the own SG is lossless
                    lost += link["packets_lost"]
                    used += link["steps_used"]
    p = 0.05
    rate = lost / used
    sigma = math.sqrt(p * (1 - p) / used)
    print(f"loss rate {rate:.4f} over {used} link-steps (p = {p}, sigma {sigma:.4f})")
    if abs(rate - p) > 4 * sigma:
        fail(f"loss rate {rate} is not Bernoulli({p})")
    print("launch checks passed")


if __name__ == "__main__":
    main()
