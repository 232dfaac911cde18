#!/usr/bin/python3
"""A secure lockstep run equals the plain one (tests/CMakeLists.txt: launch.secure_equivalence).

Runs `wadc launch` of scenarios/launch/equivalence.yaml twice, plain and with --secure (the
project folder of the fixture security.folders), on domains of their own, then checks:
  - every process of the secure run took its identity (its log says DDS Security is on);
  - the two trajectory.csv are the same, row by row, to the last digit;
  - neither run missed a step's deadline, and neither left a process or shared memory.
Usage: secure_launch_checks.py WADC SCENARIO SECURITY_DIR WORK_DIR PLAIN_DOMAIN SECURE_DOMAIN
"""
import json
import pathlib
import shutil
import subprocess
import sys

from dds_test_support import expect_nothing_left, fail, shm_files


def launch(wadc, scenario, out, domain, extra=()):
    shm_before = shm_files()
    run = subprocess.run([wadc, "launch", scenario, "--out", str(out), "--domain", domain, "--no-plot", *extra],
                         timeout=600)
    if run.returncode != 0:
        fail(f"wadc launch {' '.join(extra)} exited with {run.returncode}")
    expect_nothing_left(out, shm_before)
    grid = json.loads((out / "grid_sim.json").read_text())
    if grid["deadline_misses"]:
        fail(f"{out}: deadline misses {grid['deadline_misses'][:5]}")
    print(f"{out.name}: {grid['steps']} steps, {grid['wall_per_step_ms']:.3f} ms per step")
    return (out / "trajectory.csv").read_text().splitlines()


def main():
    wadc, scenario, security, work, plain_domain, secure_domain = sys.argv[1:7]
    work = pathlib.Path(work)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    plain = launch(wadc, scenario, work / "plain", plain_domain)
    secure = launch(wadc, scenario, work / "secure", secure_domain, ("--secure", security))

    logs = sorted((work / "secure" / "logs").glob("*.log"))
    unsecured = [log.name for log in logs if "DDS Security on" not in log.read_text()]
    if len(logs) != 9 or unsecured:
        fail(f"of {len(logs)} processes, these ran without security: {unsecured}")
    if len(plain) != len(secure) or plain[0] != secure[0]:
        fail(f"trajectories differ in shape: {len(plain)} vs {len(secure)} lines")
    differing = [r for r, (a, b) in enumerate(zip(plain, secure)) if a != b]
    if differing:
        fail(f"{len(differing)} rows differ, the first at row {differing[0]}")
    print(f"the secure trajectory equals the plain one: {len(plain) - 1} rows")
    print("secure launch checks passed")


if __name__ == "__main__":
    main()
